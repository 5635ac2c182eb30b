# FindCHOLMOD: SuiteSparse's CHOLMOD (Debian 12: libsuitesparse-dev 5.12), which ships neither a
# CMake config nor a pkg-config file. Defines the IMPORTED target SuiteSparse::cholmod (the
# include directory as SYSTEM, linking libsuitesparseconfig too) and CHOLMOD_FOUND.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CHOLMOD
  REQUIRED_VARS CHOLMOD_LIBRARY SUITESPARSE_CONFIG_LIBRARY CHOLMOD_INCLUDE_DIR)
mark_as_advanced(CHOLMOD_INCLUDE_DIR CHOLMOD_LIBRARY SUITESPARSE_CONFIG_LIBRARY)

if(CHOLMOD_FOUND AND NOT TARGET SuiteSparse::cholmod)
  add_library(SuiteSparse::suitesparseconfig UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::suitesparseconfig PROPERTIES
    IMPORTED_LOCATION ${SUITESPARSE_CONFIG_LIBRARY})
  add_library(SuiteSparse::cholmod UNKNOWN IMPORTED)
  # Imported targets' include directories are SYSTEM includes for their consumers.
  set_target_properties(SuiteSparse::cholmod PROPERTIES
    IMPORTED_LOCATION ${CHOLMOD_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${CHOLMOD_INCLUDE_DIR}
    INTERFACE_LINK_LIBRARIES SuiteSparse::suitesparseconfig)
endif()

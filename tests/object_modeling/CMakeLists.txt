# One test executable per unit of components/object_modeling.
foreach(unit geodesic)
  vantage_add_test(${unit}_test SOURCES ${unit}_test.cpp DEPS vantage::object_modeling)
endforeach()

# vantage::testing: linking it replaces the global operator new/delete of the binary with
# counting versions (for tests that prove a path allocates nothing).
vantage_add_library(testing SOURCES allocation_counter.cpp)

# One test executable per unit of components/object_modeling; the scenes come from sim/.
foreach(unit change_detection change_grid object_segmentation object_model_map geodesic)
  vantage_add_test(${unit}_test SOURCES ${unit}_test.cpp DEPS vantage::object_modeling vantage::sim)
endforeach()

delone_add_plugin(measure
  src/measure_plugin.cpp
  src/hausdorff_operation.cpp
  src/quality_operation.cpp)

delone_add_plugin(measure
  src/measure_plugin.cpp
  src/hausdorff_operation.cpp
  src/hausdorff_parameters.cpp
  src/quality_operation.cpp)

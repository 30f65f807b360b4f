# The delone CLI is a host like any other: it reaches the engine only through delone.h
# (via the RAII wrapper delone.hpp).
add_executable(delone_cli
  src/main.cpp
  src/exit_codes.cpp
  src/cli_parameters.cpp
  src/progress_display.cpp
  src/commands.cpp
  src/child_process.cpp
  src/batch_jobs.cpp
  src/batch_progress.cpp
  src/batch_runner.cpp
  src/batch_summary.cpp
  src/slurm_script.cpp
  src/batch_command.cpp)
delone_strict(delone_cli)
target_link_libraries(delone_cli PRIVATE delone::delone CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(delone_cli PROPERTIES OUTPUT_NAME delone
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}"
  BUILD_RPATH "$ORIGIN/../lib")
install(TARGETS delone_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

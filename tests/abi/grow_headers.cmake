# Writes a copy of delone.h and plugin.h in which every versioned struct has grown by one
# field at its end, as a later ABI minor would grow them: hosts and plugins built against it
# stand for those built against a newer header (tests/abi/versioned_structs_host.cpp).
#   cmake -DIN=engine/include/delone -DOUT=build/grown_include/delone -P grow_headers.cmake
foreach(header delone.h plugin.h)
  file(READ ${IN}/${header} text)
  foreach(s delone_attribute_info delone_io_options delone_engine_options delone_operation_info
            delone_run_options delone_services delone_operation_desc delone_plugin_desc)
    string(REPLACE "} ${s};" "  uint64_t grown_field; /* appended by a later ABI minor */\n} ${s};" text "${text}")
  endforeach()
  file(WRITE ${OUT}/${header}.new "${text}")
  file(COPY_FILE ${OUT}/${header}.new ${OUT}/${header} ONLY_IF_DIFFERENT)
  file(REMOVE ${OUT}/${header}.new)
endforeach()

/* A shared library without delone_plugin_entry. */
__attribute__((visibility("default"))) int some_other_function(void) {
  return 42;
}

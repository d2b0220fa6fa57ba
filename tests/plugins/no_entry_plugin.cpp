// A shared library that is not a peglab plugin: it exports no peglab_plugin_abi.
extern "C" int some_other_library_function() { return 42; }

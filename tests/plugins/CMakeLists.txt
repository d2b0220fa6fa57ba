# Plugins that must be refused (tests/cli/plugin_test.sh): another ABI, the other
# AddressSanitizer setting, a duplicate
# name, a throwing registration, no entry point; and extra: a benign policy and a task
# with planted mistakes for check-task.
foreach(name wrong_abi other_sanitizer other_version duplicate throwing no_entry extra)
  peglab_add_plugin(peglab_test_${name}_plugin ${name}_plugin.cpp)
  peglab_configure_target(peglab_test_${name}_plugin)
endforeach()

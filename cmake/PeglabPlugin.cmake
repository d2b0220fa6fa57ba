# peglab_add_plugin(<name> <source>...): a peglab plugin, a shared library (MODULE) linking
# peglab::plugin, loadable with `peglab --plugin <path>`. Installed with the package.
function(peglab_add_plugin name)
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE peglab::plugin)
  target_compile_features(${name} PRIVATE cxx_std_20)
  # one library per plugin; lib<name>.so as the README's examples load it
  set_target_properties(${name} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
endfunction()

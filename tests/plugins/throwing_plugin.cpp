// Throws while registering: the loader reports it as bad input naming the plugin.
#include "peglab/plugin/plugin.hpp"

PEGLAB_PLUGIN(catalog) {
  (void)catalog;
  throw peglab::InputError("this plugin needs MY_PLUGIN_DATA set");
}

// A plugin whose record says it was built the other way round with AddressSanitizer (as a
// plugin built outside a sanitizer build would be, or inside one for a plain peglab).
// Written out by hand: PEGLAB_PLUGIN would record this build's own setting.
#include "peglab/plugin/plugin.hpp"

extern "C" __attribute__((visibility("default"))) const peglab_plugin_abi_info*
peglab_plugin_abi() {
  static const peglab_plugin_abi_info info{PEGLAB_PLUGIN_ABI_VERSION, PEGLAB_VERSION_STRING,
                                           PEGLAB_PLUGIN_CXX11_ABI_, 1 - PEGLAB_PLUGIN_ASAN_};
  return &info;
}

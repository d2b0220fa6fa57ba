// A plugin whose record says it was built against another peglab minor version with this
// plugin ABI number (headers that changed without the number: refused by the version rule).
// Written out by hand: PEGLAB_PLUGIN would record this build's own version.
#include "peglab/plugin/plugin.hpp"

extern "C" __attribute__((visibility("default"))) const peglab_plugin_abi_info*
peglab_plugin_abi() {
  static const peglab_plugin_abi_info info{PEGLAB_PLUGIN_ABI_VERSION, "0.0.1",
                                           PEGLAB_PLUGIN_CXX11_ABI_, PEGLAB_PLUGIN_ASAN_};
  return &info;
}

// A plugin as an older or newer peglab would build it: its ABI record says 999.
// Written out by hand (not with PEGLAB_PLUGIN), as that other peglab's macro would.
#include "peglab/plugin/plugin.hpp"

extern "C" __attribute__((visibility("default"))) const peglab_plugin_abi_info*
peglab_plugin_abi() {
  static const peglab_plugin_abi_info info{999, "9.9.9", PEGLAB_PLUGIN_CXX11_ABI_,
                                           PEGLAB_PLUGIN_ASAN_};
  return &info;
}

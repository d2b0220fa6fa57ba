#pragma once
// Writing a peglab plugin: a shared library with one PEGLAB_PLUGIN block that registers any
// of tasks, policies, learners and backends, e.g.
//
//   #include "peglab/plugin/plugin.hpp"
//   PEGLAB_PLUGIN(catalog) {
//     catalog.tasks.add(my_task_entry());
//     catalog.learners.add(my_learner_entry());
//   }
//
// built with `find_package(peglab CONFIG)` and `peglab_add_plugin(NAME sources...)` (or any
// shared library linking peglab::plugin), and loaded by `peglab --plugin PATH`,
// PEGLAB_PLUGIN_PATH or `plugins = [...]` in an experiment or suite file (README
// "Plugins"). The block runs once, when the plugin is loaded, on an empty Catalog whose
// entries are then added to the program's; a name already known is refused naming both
// origins. The library is never unloaded: its entries' code must outlive every use.

#include "peglab/core/version.hpp"
#include "peglab/plugin/catalog.hpp"

/// The plugin ABI: raised whenever a type a plugin shares with the program (Catalog, the
/// registries' entries, Task, World, Policy, Learner, ParamSet) changes its layout or its
/// virtual functions (4: a study states its claims as Findings, study/report.hpp). A plugin
/// built for another ABI is refused when loaded.
#if defined(PEGLAB_PLUGIN_ABI_VERSION) && PEGLAB_PLUGIN_ABI_VERSION != 4
#error \
    "PEGLAB_PLUGIN_ABI_VERSION is set by peglab/plugin/plugin.hpp, not by the build: a plugin declaring another ABI than its headers' would be loaded with the wrong layout"
#endif
#undef PEGLAB_PLUGIN_ABI_VERSION
#define PEGLAB_PLUGIN_ABI_VERSION 4

/// What a plugin says about how it was built (C layout, read before anything else).
struct peglab_plugin_abi_info {
  int abi_version;             ///< PEGLAB_PLUGIN_ABI_VERSION the plugin was compiled with
  const char* peglab_version;  ///< PEGLAB_VERSION_STRING of the headers it was compiled with
  int cxx11_string_abi;        ///< _GLIBCXX_USE_CXX11_ABI: the std::string layout (-1 unknown)
  /// 1 if compiled with AddressSanitizer: Eigen then allocates its own aligned blocks
  /// instead of using malloc's, so memory allocated on one side cannot be freed on the other
  int address_sanitizer;
};

#if defined(_GLIBCXX_USE_CXX11_ABI)
#define PEGLAB_PLUGIN_CXX11_ABI_ _GLIBCXX_USE_CXX11_ABI
#else
#define PEGLAB_PLUGIN_CXX11_ABI_ (-1)
#endif

#if defined(__SANITIZE_ADDRESS__)
#define PEGLAB_PLUGIN_ASAN_ 1
#else
#define PEGLAB_PLUGIN_ASAN_ 0
#endif

#define PEGLAB_PLUGIN_EXPORT_ extern "C" __attribute__((visibility("default")))
#define PEGLAB_PLUGIN_CONCAT2_(a, b) a##b
#define PEGLAB_PLUGIN_CONCAT_(a, b) PEGLAB_PLUGIN_CONCAT2_(a, b)
/// The versioned entry point: peglab_plugin_register_v<ABI>.
#define PEGLAB_PLUGIN_ENTRY_NAME_ \
  PEGLAB_PLUGIN_CONCAT_(peglab_plugin_register_v, PEGLAB_PLUGIN_ABI_VERSION)

/// Declares the plugin's registration block; `catalog` names the Catalog& it fills.
#define PEGLAB_PLUGIN(catalog)                                                                 \
  PEGLAB_PLUGIN_EXPORT_ const peglab_plugin_abi_info* peglab_plugin_abi() {                    \
    static const peglab_plugin_abi_info info{PEGLAB_PLUGIN_ABI_VERSION, PEGLAB_VERSION_STRING, \
                                             PEGLAB_PLUGIN_CXX11_ABI_, PEGLAB_PLUGIN_ASAN_};   \
    return &info;                                                                              \
  }                                                                                            \
  static void peglab_plugin_register_block_(::peglab::Catalog& catalog);                       \
  PEGLAB_PLUGIN_EXPORT_ void PEGLAB_PLUGIN_ENTRY_NAME_(::peglab::Catalog* peglab_catalog) {    \
    peglab_plugin_register_block_(*peglab_catalog);                                            \
  }                                                                                            \
  static void peglab_plugin_register_block_(::peglab::Catalog& catalog)

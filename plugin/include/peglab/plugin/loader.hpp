#pragma once
// Loading plugins (peglab/plugin/plugin.hpp) into a Catalog at run time.

#include <string>
#include <string_view>

#include "peglab/plugin/catalog.hpp"

namespace peglab {

/// The plugin ABI this program was built with (PEGLAB_PLUGIN_ABI_VERSION).
int plugin_abi_version();

/// Whether two peglab versions ("major.minor.patch") share major.minor: the rule by which a
/// plugin built against one loads into the other.
bool same_minor_version(const std::string& a, const std::string& b);

/// Loads the shared library at path and adds what it registers to catalog, with origin
/// "plugin <canonical path>". named_by says where the path was given, for messages
/// ("--plugin", "PEGLAB_PLUGIN_PATH", "<file>:<line>: plugins"). A path already loaded is
/// not loaded again. InputError (nothing added) if the file is missing, is not a shared
/// library, exports no peglab entry point, was built for another plugin ABI or C++ string
/// ABI, throws while registering, or registers a name the catalog already has.
const PluginRecord& load_plugin(Catalog& catalog, const std::string& path,
                                const std::string& named_by);

/// Loads every plugin a PEGLAB_PLUGIN_PATH value names: ':'-separated shared libraries or
/// folders, a folder standing for its *.so files in name order; empty elements are skipped.
void load_plugin_path(Catalog& catalog, const std::string& value);

/// SHA-256 of a file's bytes, lower-case hex (OpenSSL). RunError if it cannot be read.
std::string sha256_of_file(const std::string& path);
/// SHA-256 of a string's bytes, lower-case hex.
std::string sha256_of_text(std::string_view text);

}  // namespace peglab

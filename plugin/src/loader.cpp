#include "peglab/plugin/loader.hpp"

#include <dlfcn.h>
#include <fmt/format.h>
#include <openssl/evp.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <memory>

#include "peglab/core/errors.hpp"
#include "peglab/plugin/plugin.hpp"

namespace peglab {
namespace {

namespace fs = std::filesystem;

constexpr const char* kAbiSymbol = "peglab_plugin_abi";
#define PEGLAB_STRINGIFY2_(x) #x
#define PEGLAB_STRINGIFY_(x) PEGLAB_STRINGIFY2_(x)
constexpr const char* kEntrySymbol = PEGLAB_STRINGIFY_(PEGLAB_PLUGIN_ENTRY_NAME_);

using AbiFunction = const peglab_plugin_abi_info* (*)();
using EntryFunction = void (*)(Catalog*);

template <class Entry>
void merge(Registry<Entry>& into, const Registry<Entry>& from, const std::string& origin) {
  for (const Entry& e : from.entries()) into.add(e, origin);
}

// Every name the plugin registers must be new: checked for every registry before any
// is changed, so that a refused plugin leaves the catalog as it was.
template <class Entry>
void check_new(const Registry<Entry>& into, const Registry<Entry>& from, const std::string& origin,
               const std::string& where) {
  for (const Entry& e : from.entries()) {
    if (into.find(e.name) != nullptr) {
      throw InputError(where + into.kind() + " '" + e.name + "' is registered twice: by " +
                       into.origin(e.name) + " and by " + origin);
    }
  }
}

// A plugin's study draws its figures with a module beside the plugin's library (or a
// folder relative to it), unless it names an absolute one
void place_figures(Registry<StudyEntry>& studies, const std::string& library) {
  Registry<StudyEntry> placed(studies.kind());
  const std::filesystem::path folder = std::filesystem::path(library).parent_path();
  for (StudyEntry e : studies.entries()) {
    if (e.figures_dir.empty() || std::filesystem::path(e.figures_dir).is_relative()) {
      e.figures_dir = (folder / e.figures_dir).lexically_normal().string();
    }
    placed.add(std::move(e));
  }
  studies = std::move(placed);
}

}  // namespace

int plugin_abi_version() { return PEGLAB_PLUGIN_ABI_VERSION; }

bool same_minor_version(const std::string& a, const std::string& b) {
  // "major.minor.patch": the part before the second dot
  const auto minor_of = [](const std::string& v) {
    const std::size_t first = v.find('.');
    return first == std::string::npos ? v : v.substr(0, v.find('.', first + 1));
  };
  return !a.empty() && minor_of(a) == minor_of(b);
}

namespace {

// SHA-256 of what feed() gives it, lower-case hex
template <typename Feed>
std::string sha256_hex_of(Feed&& feed) {
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) {
    throw RunError("OpenSSL could not start a SHA-256");
  }
  feed([&](const char* data, std::size_t size) { EVP_DigestUpdate(ctx.get(), data, size); });
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int size = 0;
  EVP_DigestFinal_ex(ctx.get(), digest.data(), &size);
  std::string hex;
  for (unsigned int i = 0; i < size; ++i) hex += fmt::format("{:02x}", digest[i]);
  return hex;
}

}  // namespace

std::string sha256_of_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RunError("cannot read '" + path + "' to compute its SHA-256");
  std::string hex = sha256_hex_of([&](auto&& update) {
    std::array<char, 1 << 16> buffer{};
    while (in) {
      in.read(buffer.data(), buffer.size());
      if (in.gcount() > 0) update(buffer.data(), static_cast<std::size_t>(in.gcount()));
    }
  });
  if (in.bad()) throw RunError("error reading '" + path + "' for its SHA-256");
  return hex;
}

std::string sha256_of_text(std::string_view text) {
  return sha256_hex_of([&](auto&& update) { update(text.data(), text.size()); });
}

namespace {

// What the plugin says about how it was built, against this program: the plugin ABI, the
// peglab version, the std::string ABI and the sanitizer setting. Returns the version.
std::string check_build_record(const peglab_plugin_abi_info* info, const std::string& where,
                               const std::string& canonical) {
  const std::string built_with =
      info != nullptr && info->peglab_version != nullptr ? info->peglab_version : "?";
  if (info == nullptr || info->abi_version != PEGLAB_PLUGIN_ABI_VERSION) {
    throw InputError(fmt::format(
        "{}plugin '{}' was built for plugin ABI {} (peglab {}); this peglab {} has plugin ABI {}: "
        "rebuild the plugin against this peglab",
        where, canonical, info != nullptr ? info->abi_version : -1, built_with,
        PEGLAB_VERSION_STRING, PEGLAB_PLUGIN_ABI_VERSION));
  }
  // the documented rule (docs/plugins.md): before 1.0 a plugin loads into the peglab
  // major.minor it was built for (the ABI number catches layout changes; the version
  // catches a plugin built against other headers that kept the number)
  if (!same_minor_version(built_with, PEGLAB_VERSION_STRING)) {
    throw InputError(fmt::format(
        "{}plugin '{}' was built against peglab {}; this is peglab {}: a plugin loads into "
        "the major.minor version it was built for; rebuild the plugin against this peglab",
        where, canonical, built_with, PEGLAB_VERSION_STRING));
  }
  if (info->cxx11_string_abi != PEGLAB_PLUGIN_CXX11_ABI_) {
    throw InputError(fmt::format(
        "{}plugin '{}' was compiled with _GLIBCXX_USE_CXX11_ABI={}, this peglab with {}: their "
        "std::string types differ; rebuild the plugin with the same setting",
        where, canonical, info->cxx11_string_abi, PEGLAB_PLUGIN_CXX11_ABI_));
  }
  if (info->address_sanitizer != PEGLAB_PLUGIN_ASAN_) {
    throw InputError(fmt::format(
        "{}plugin '{}' was compiled {} AddressSanitizer, this peglab {} it: the sanitizer's "
        "runtime and Eigen's allocation setting must be the same on both sides for their "
        "matrices to pass between them; build both the same way (the flags come with "
        "peglab::plugin)",
        where, canonical, info->address_sanitizer != 0 ? "with" : "without",
        PEGLAB_PLUGIN_ASAN_ != 0 ? "with" : "without"));
  }
  return built_with;
}

}  // namespace

const PluginRecord& load_plugin(Catalog& catalog, const std::string& path,
                                const std::string& named_by) {
  const std::string where = named_by.empty() ? std::string() : named_by + ": ";
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(where + "plugin '" + path + "' does not exist");
  if (!fs::is_regular_file(path, ec)) {
    throw InputError(where + "plugin '" + path + "' is not a file (a shared library, .so)");
  }
  const std::string canonical = fs::canonical(path, ec).string();
  for (const PluginRecord& r : catalog.plugins) {
    if (r.path == canonical) return r;
  }
  const std::string origin = "plugin " + canonical;

  // RTLD_LOCAL: two plugins may use the same helper names. Never dlclose'd (plugin.hpp).
  void* handle = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw InputError(where + "cannot load plugin '" + canonical +
                     "': " + (why != nullptr ? why : "unknown dlopen error"));
  }
  auto abi = reinterpret_cast<AbiFunction>(dlsym(handle, kAbiSymbol));
  if (abi == nullptr) {
    throw InputError(where + "'" + canonical + "' is not a peglab plugin: it exports no " +
                     kAbiSymbol + " (declare its registration with PEGLAB_PLUGIN from " +
                     "peglab/plugin/plugin.hpp)");
  }
  const std::string built_with = check_build_record(abi(), where, canonical);
  auto entry = reinterpret_cast<EntryFunction>(dlsym(handle, kEntrySymbol));
  if (entry == nullptr) {
    throw InputError(where + "plugin '" + canonical + "' declares plugin ABI " +
                     std::to_string(PEGLAB_PLUGIN_ABI_VERSION) + " but exports no " + kEntrySymbol);
  }

  Catalog added;
  try {
    entry(&added);
  } catch (const std::exception& e) {
    throw InputError(where + "plugin '" + canonical + "' failed while registering: " + e.what());
  }
  check_new(catalog.backends, added.backends, origin, where);
  check_new(catalog.tasks, added.tasks, origin, where);
  check_new(catalog.policies, added.policies, origin, where);
  check_new(catalog.learners, added.learners, origin, where);
  check_new(catalog.studies, added.studies, origin, where);
  place_figures(added.studies, canonical);
  merge(catalog.backends, added.backends, origin);
  merge(catalog.tasks, added.tasks, origin);
  merge(catalog.policies, added.policies, origin);
  merge(catalog.learners, added.learners, origin);
  merge(catalog.studies, added.studies, origin);
  catalog.plugins.push_back({canonical, sha256_of_file(canonical), named_by, built_with});
  return catalog.plugins.back();
}

void load_plugin_path(Catalog& catalog, const std::string& value) {
  std::size_t start = 0;
  while (start <= value.size()) {
    const std::size_t end = std::min(value.find(':', start), value.size());
    const std::string element = value.substr(start, end - start);
    start = end + 1;
    if (element.empty()) continue;
    std::error_code ec;
    if (fs::is_directory(element, ec)) {
      std::vector<std::string> libraries;
      for (const fs::directory_entry& e : fs::directory_iterator(element, ec)) {
        if (e.is_regular_file() && e.path().extension() == ".so") {
          libraries.push_back(e.path().string());
        }
      }
      std::sort(libraries.begin(), libraries.end());
      for (const std::string& lib : libraries) load_plugin(catalog, lib, "PEGLAB_PLUGIN_PATH");
    } else {
      load_plugin(catalog, element, "PEGLAB_PLUGIN_PATH");
    }
  }
}

}  // namespace peglab

#pragma once
// What a suite study registers (the Study interface itself is peglab/study/study.hpp, a
// layer above the catalog: the catalog keeps the factory, the suite runner calls it).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "peglab/core/params.hpp"

namespace peglab {

class Study;
class SuiteContext;

struct StudyEntry {
  /// Its table in a suite file: [name] (a study may also read [name.<sub>] tables).
  std::string name;
  std::string description;  ///< one line
  /// Its table's keys, with kinds, defaults and ranges: what `peglab list --params` shows
  /// (the study reads and checks them itself when it loads).
  std::vector<ParamSpec> keys;
  /// Where it comes among a suite's studies: the order they are loaded in (a study may
  /// look up those loaded before it), their units are planned in and their report parts
  /// appear in. Built-ins use 10-90; 100 (the default) puts a plugin's after them.
  int order = 100;
  /// The Python module that draws its figures ("" if none): a file name in figures_dir.
  std::string figures_module;
  /// Where figures_module is. Built-ins: set by peglab; a plugin's: its library's folder
  /// when left empty (the plugin loader fills it), else a path relative to that folder or
  /// absolute.
  std::string figures_dir;
  /// The study the suite file asks for, or null when the file does not have its table
  /// (the study is off). InputError naming file, line and key on bad input.
  std::function<std::unique_ptr<Study>(SuiteContext&)> load;
};

}  // namespace peglab

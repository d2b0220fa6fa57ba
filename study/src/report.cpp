// report.md: a skeleton that collects the studies' parts. The header says what ran; each
// study writes its part with its figures under it; the claims of every part are collected
// into one section; the input files follow in an appendix.

#include "peglab/study/report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "peglab/core/errors.hpp"
#include "peglab/stats/stats.hpp"
#include "peglab/stats/tests.hpp"
#include "suite_spec.hpp"

namespace peglab {

ReportWriter::ReportWriter(std::string figures_dir) : figures_dir_(std::move(figures_dir)) {}

void ReportWriter::line(const std::string& text) { body_ += text + "\n"; }
void ReportWriter::text(const std::string& markdown) { body_ += markdown; }

bool ReportWriter::drawn(const std::string& file) const {
  std::error_code ec;
  return std::filesystem::exists(std::filesystem::path(figures_dir_) / file, ec);
}

bool ReportWriter::exists(const std::string& relative) const {
  std::error_code ec;
  return std::filesystem::exists(std::filesystem::path(figures_dir_).parent_path() / relative, ec);
}

void ReportWriter::figure(const std::string& file, const std::string& caption) {
  placed_.insert(file);
  if (!drawn(file)) return;
  line(fmt::format("![{}](figures/{})", caption, file));
  line();
  line("*" + caption + "*");
  line();
}

void ReportWriter::claims(std::vector<Finding> family) {
  decide_family(family);
  for (Finding& f : family) findings_.push_back(std::move(f));
}
void ReportWriter::claim(Finding finding) { claims({std::move(finding)}); }
void ReportWriter::headline(const std::string& markdown) { headlines_ += markdown; }
void ReportWriter::claims_note(const std::string& text) { notes_.push_back(text); }
void ReportWriter::after_claims(const std::string& markdown) { closing_ += markdown; }

std::string p_text(double p) {
  if (std::isnan(p)) return "–";
  if (p < 1e-6) return "p < 1e-6";
  return fmt::format("p = {:.3g}", p);
}

void decide_family(std::vector<Finding>& family, double alpha) {
  std::vector<double> p_for, p_against;
  std::vector<std::size_t> tested;  // no estimate: not a member of the family
  for (std::size_t i = 0; i < family.size(); ++i) {
    if (std::isnan(family[i].p_for) || std::isnan(family[i].p_against)) continue;
    tested.push_back(i);
    p_for.push_back(family[i].p_for);
    p_against.push_back(family[i].p_against);
  }
  const std::vector<double> adj_for = holm_adjust(p_for), adj_against = holm_adjust(p_against);
  for (Finding& f : family) f.verdict = "no estimate";
  for (std::size_t j = 0; j < tested.size(); ++j) {
    Finding& f = family[tested[j]];
    f.family_size = tested.size();
    f.p_for_adjusted = adj_for[j];
    f.p_against_adjusted = adj_against[j];
    // a significant contradiction wins: a union claim ("at some magnitude, and never the
    // other way") can have both
    f.verdict = adj_against[j] <= alpha ? "does not agree"
                : adj_for[j] <= alpha   ? "agrees"
                                        : "inconclusive";
  }
}

std::string sample_to_decide(int needed, const std::string& unit, const std::string& level) {
  if (needed == 0) return "no number of " + unit + " decides it: the observed effect is nil.";
  if (needed < 0) return "";
  return fmt::format("about {} {} at the observed effect (power 0.8, {}).", needed, unit, level);
}

std::string Finding::bullet() const {
  std::string where = engine + (scope.empty() ? "" : ", " + scope);
  std::string p;
  if (verdict != "no estimate") {
    p = fmt::format(" — for the claim {}, against it {}", p_text(p_for_adjusted),
                    p_text(p_against_adjusted));
    if (family_size > 1) {
      p += fmt::format(" (Holm over the {} engines and groups of this claim; unadjusted {}, {})",
                       family_size, p_text(p_for), p_text(p_against));
    }
  }
  std::string r =
      fmt::format("- **{}, {}** — {}. Test: {}{}. {}.", where, claim, verdict, test, p, effect);
  if (!sample.empty()) r += " Sample: " + sample + ".";
  if (!details.empty()) r += " " + details;
  if (verdict == "inconclusive" && !to_decide.empty()) r += " To decide it: " + to_decide;
  return r;
}

std::string median_iqr(const std::vector<double>& v) {
  if (v.empty()) return "–";
  return fmt::format("{:.0f} [{:.0f}, {:.0f}]", quantile(v, 0.5), quantile(v, 0.25),
                     quantile(v, 0.75));
}

std::string markdown_table(const std::vector<std::string>& header,
                           const std::vector<std::vector<std::string>>& rows) {
  std::string out = "|", rule = "|";
  for (const std::string& h : header) {
    out += " " + h + " |";
    rule += "---|";
  }
  out += "\n" + rule + "\n";
  for (const std::vector<std::string>& row : rows) {
    out += "|";
    for (const std::string& cell : row) out += " " + cell + " |";
    out += "\n";
  }
  return out;
}

namespace suite_detail {
namespace {

namespace fs = std::filesystem;

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string header(const SuiteSpec& spec, const FinishInputs& inputs) {
  std::string r = "# peglab suite report\n\n";
  if (!spec.description.empty()) r += spec.description + "\n";
  r += "\n";
  std::string seeds, backends;
  for (std::uint64_t s : spec.context->seeds()) {
    seeds += fmt::format("{}{}", seeds.empty() ? "" : ", ", s);
  }
  for (const std::string& b : spec.context->backends()) {
    backends += (backends.empty() ? "" : ", ") + b;
  }
  r += fmt::format("- suite file: `{}`\n", spec.path);
  r += fmt::format("- engines: {}; seeds: {}\n", backends, seeds);
  if (spec.plugins.empty()) {
    r += "- plugins: none (built-in tasks, policies, learners, engines and studies only)\n";
  }
  for (const PluginRecord& p : spec.plugins) {
    r += fmt::format("- plugin: `{}`, SHA-256 `{}`\n", p.path, p.sha256);
  }
  r += fmt::format("- wall time of the last invocation: {:.0f} s with {}\n", inputs.wall_seconds,
                   inputs.parallelism);
  r += "- machine-readable results: `results.sqlite` (one transaction per finished unit); CSV "
       "exports in `csv/`; how each figure is drawn: `figures.toml`\n\n";
  return r;
}

// The suite file and each input file once, with what uses it
std::string appendix(const SuiteSpec& spec) {
  std::string r = "## Appendix: the input files\n\n";
  r += fmt::format("The suite file `{}`:\n\n```toml\n{}", spec.path, spec.text);
  if (!spec.text.empty() && spec.text.back() != '\n') r += "\n";
  r += "```\n";
  for (const StudyInput& f : spec.files) {
    const std::string text = read_file(f.path);
    r += fmt::format("\nThe file `{}`, used by {}:\n\n```toml\n{}", f.path, f.used_by, text);
    if (!text.empty() && text.back() != '\n') r += "\n";
    r += "```\n";
  }
  return r;
}

// One row per finding, the verdicts first: what a reader needs at a glance
std::string findings_table(const std::vector<ReportWriter>& parts) {
  std::vector<std::vector<std::string>> rows;
  for (const ReportWriter& w : parts) {
    for (const Finding& f : w.findings()) {
      const bool tested = f.verdict != "no estimate";
      rows.push_back({f.claim, f.engine + (f.scope.empty() ? "" : ", " + f.scope), f.verdict,
                      f.effect, tested ? p_text(f.p_for_adjusted) : "–",
                      tested ? p_text(f.p_against_adjusted) : "–", f.sample});
    }
  }
  if (rows.empty()) return "";
  std::string r = "## Findings\n\n";
  r += fmt::format(
      "Each claim is decided by the one-sided test stated with it under \"Claims, checked\", at "
      "level {:g} after Holm's adjustment over the engines and groups on which the claim is "
      "checked: *does not agree* when the test against it rejects, else *agrees* when the test "
      "for it does, else *inconclusive* (a tie never decides); how many seeds would decide an "
      "inconclusive one is on its line there (docs/statistics.md).\n\n",
      kClaimAlpha);
  r += markdown_table(
      {"claim", "where", "verdict", "effect", "p for (Holm)", "p against (Holm)", "sample"}, rows);
  return r + "\n";
}

std::string claims_section(const std::vector<ReportWriter>& parts) {
  std::string r = "## Claims, checked\n\n";
  std::size_t count = 0;
  for (const ReportWriter& w : parts) {
    for (const std::string& note : w.claims_notes()) r += note + "\n\n";
  }
  for (const ReportWriter& w : parts) {
    for (const Finding& f : w.findings()) r += f.bullet() + "\n";
    count += w.findings().size();
  }
  if (count == 0) {
    r += "No study of this suite checks a claim (the seed report's are checked by its studies: "
         "learning groups with FD, REINFORCE and PI², the landscape's arrows and the section-6 "
         "studies).\n";
  }
  r += "\n";
  for (const ReportWriter& w : parts) r += w.closing();
  return r;
}

}  // namespace

void write_report(const SuiteSpec& spec, const ResultStore& store, const std::string& out,
                  const FinishInputs& inputs, const std::string& figures_note) {
  const std::string figures_dir = (fs::path(out) / "figures").string();
  std::string r = header(spec, inputs);
  if (!figures_note.empty()) r += "Figures were not made: " + figures_note + "\n\n";
  std::vector<ReportWriter> parts;
  std::string body;
  for (const auto& [name, study] : spec.context->studies()) {
    ReportWriter& w = parts.emplace_back(figures_dir);
    study->report(store, w);
    // every figure that was drawn is shown: one the part did not place goes at its end
    for (const FigureSpec& f : study->figures(store)) {
      if (w.placed().count(f.file) == 0) w.figure(f.file, f.caption);
    }
    body += w.body();
  }
  r += findings_table(parts);  // the findings first, then the headlines, then the parts
  for (const ReportWriter& w : parts) r += w.headlines();
  r += body;
  r += claims_section(parts);
  r += appendix(spec);
  const std::string path = (fs::path(out) / "report.md").string();
  std::ofstream file(path);
  if (!file) throw RunError("cannot write '" + path + "'");
  file << r;
  if (!file) throw RunError("cannot write '" + path + "'");
}

}  // namespace suite_detail
}  // namespace peglab

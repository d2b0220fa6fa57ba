#pragma once
// Writing a study's part of a suite's report.md: Markdown text, the study's figures where
// they belong (each shown only if it was drawn, and every drawn one shown: a declared
// figure the part did not place is appended at its end), and its findings: claims decided
// by stated tests, which the report collects into its findings table and its claims section.
//
// The report's skeleton (study/src/report.cpp): a header (suite file, engines, seeds,
// plugins, wall time), "Findings" (one row per claim and engine), the headlines (e.g. the
// discretisation verdict), each study's part in the suite's order, "Claims, checked" (each
// finding with its rule and numbers), and an appendix with the input files.

#include <limits>
#include <set>
#include <string>
#include <vector>

namespace peglab {

/// The significance level of every claim's test (docs/statistics.md).
inline constexpr double kClaimAlpha = 0.05;

/// A claim checked by a stated test. The study states the test and gives two one-sided
/// p-values, for the claim's direction and against it; decide_family() adjusts them over
/// the family (Holm) and sets the verdict: "does not agree" when the adjusted p against the
/// claim is at most alpha, else "agrees" when the adjusted p for it is, else
/// "inconclusive" (a tie never decides); "no estimate" when there was nothing to test.
struct Finding {
  std::string claim;   ///< the claim as the seed words it, with where it makes it
  std::string engine;  ///< the engine the data came from
  std::string scope;   ///< more of where (group, learner, noise kind); may be empty
  std::string test;    ///< the rule: test, direction, how the parts combine
  double p_for = std::numeric_limits<double>::quiet_NaN();      ///< NaN: no estimate
  double p_against = std::numeric_limits<double>::quiet_NaN();  ///< NaN: no estimate
  std::string effect;     ///< the measured effect in a few numbers (the findings table)
  std::string sample;     ///< what was counted ("3 seeds per learner")
  std::string to_decide;  ///< the sample that would decide it at the observed effect
  std::string details;    ///< further numbers (the claims section only)
  // set by decide_family()
  std::string verdict;
  double p_for_adjusted = std::numeric_limits<double>::quiet_NaN();
  double p_against_adjusted = std::numeric_limits<double>::quiet_NaN();
  std::size_t family_size = 1;

  /// The claims section's bullet: claim, verdict, rule, p-values, numbers.
  std::string bullet() const;
};

/// Holm's adjustment over one family (a claim's findings on every engine: the family a
/// reader scans for "which engines agree"), separately for and against, then each verdict.
void decide_family(std::vector<Finding>& family, double alpha = kClaimAlpha);

/// What an inconclusive claim's line says would decide it: "about N <unit> at the observed
/// effect (power 0.8, <level>)." for N > 0; that no sample does for N == 0 (the observed
/// effect is nil); "" when it could not be computed (N < 0). `level` says at which level
/// the count was made (e.g. 0.05 over the claim's parts and engines).
std::string sample_to_decide(int needed, const std::string& unit, const std::string& level);
/// The level of a claim decided by one test per engine.
inline constexpr const char* kSingleTestLevel =
    "level 0.05 for this test; the adjustment over the engines asks somewhat more";

/// "p = 0.031" (three significant digits; "p < 1e-6" below that; "–" for NaN).
std::string p_text(double p);

class ReportWriter {
 public:
  /// figures_dir: where the PNGs are; they are linked as figures/<file>.
  explicit ReportWriter(std::string figures_dir);

  /// A line of Markdown (and its newline).
  void line(const std::string& text = "");
  /// Markdown appended as it is.
  void text(const std::string& markdown);
  /// The figure (and its caption in italics under it) if it was drawn; nothing if not.
  void figure(const std::string& file, const std::string& caption);
  /// Whether figures/<file> exists.
  bool drawn(const std::string& file) const;
  /// Whether a file of the results folder exists (a path relative to report.md).
  bool exists(const std::string& relative) const;
  /// A family of findings (one claim on every engine, say): decided together
  /// (decide_family) and listed in the findings table and claims section in this order.
  void claims(std::vector<Finding> family);
  /// A finding that is a family of its own.
  void claim(Finding finding);
  /// A short paragraph placed right after the findings table (a verdict a reader needs
  /// before the parts, such as whether the physics step is converged).
  void headline(const std::string& markdown);
  /// A line placed at the top of the claims section (e.g. what was not checked, and why).
  void claims_note(const std::string& text);
  /// Markdown placed after the claims list (e.g. the claims compared across steps).
  void after_claims(const std::string& markdown);

  const std::string& body() const { return body_; }
  const std::vector<Finding>& findings() const { return findings_; }
  const std::string& headlines() const { return headlines_; }
  const std::vector<std::string>& claims_notes() const { return notes_; }
  const std::string& closing() const { return closing_; }
  /// The figures placed so far.
  const std::set<std::string>& placed() const { return placed_; }

 private:
  std::string figures_dir_;
  std::string body_;
  std::vector<Finding> findings_;
  std::string headlines_;
  std::vector<std::string> notes_;
  std::string closing_;
  std::set<std::string> placed_;
};

/// "median [q25, q75]" of a sample, rounded to whole numbers; "–" when it is empty.
std::string median_iqr(const std::vector<double>& values);

/// "| a | b |" rows: a Markdown table with a header row.
std::string markdown_table(const std::vector<std::string>& header,
                           const std::vector<std::vector<std::string>>& rows);

}  // namespace peglab

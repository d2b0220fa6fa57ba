#pragma once
// Writing a study's part of a suite's report.md: Markdown text, the study's figures where
// they belong (each shown only if it was drawn, and every drawn one shown: a declared
// figure the part did not place is appended at its end), and its claims, which the report
// collects into one section after the parts.
//
// The report's skeleton (study/src/report.cpp): a header (suite file, engines, seeds,
// plugins, wall time), each study's part in the suite's order, "Claims, checked", and an
// appendix with the input files.

#include <set>
#include <string>
#include <vector>

namespace peglab {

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
  /// A claim with its verdict, one Markdown bullet ("- **...** — agrees. ..."), listed in
  /// the report's claims section in the order claimed.
  void claim(const std::string& bullet);
  /// A line placed at the top of the claims section (e.g. what was not checked, and why).
  void claims_note(const std::string& text);
  /// Markdown placed after the claims list (e.g. the claims compared across steps).
  void after_claims(const std::string& markdown);

  const std::string& body() const { return body_; }
  const std::vector<std::string>& claims() const { return claims_; }
  const std::vector<std::string>& claims_notes() const { return notes_; }
  const std::string& closing() const { return closing_; }
  /// The figures placed so far.
  const std::set<std::string>& placed() const { return placed_; }

 private:
  std::string figures_dir_;
  std::string body_;
  std::vector<std::string> claims_;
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

// Tests of lib/report: the PDF has the expected text (pdftotext) and page count (pdfinfo), the
// HTML is well-formed XML (xmllint) and references existing images, the comparison ranks by
// utilisation, and number formatting.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "core/error.hpp"
#include "io/synthetic.hpp"
#include "io/text.hpp"
#include "render/render.hpp"
#include "report/model.hpp"
#include "report/report.hpp"

namespace fs = std::filesystem;
using namespace bd;

namespace {
std::string tmpdir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("bd_report_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}
std::string run(const std::string& cmd) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(::popen(cmd.c_str(), "r"), ::pclose);
  std::string out;
  char b[4096];
  size_t n;
  while (p && (n = std::fread(b, 1, sizeof b, p.get())) > 0) out.append(b, n);
  return out;
}
bool have(const char* tool) { return std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) == 0; }
}  // namespace

TEST(ReportFormat, Numbers) {
  EXPECT_EQ(report::fmt_number(1108.123, 4), "1108");
  EXPECT_EQ(report::fmt_number(0.64321, 3), "0.643");
  EXPECT_EQ(report::fmt_number(2.5e8, 3), "2.50e+08");
  EXPECT_EQ(report::fmt_number(0.0, 3), "0");
  const auto q = report::fmt_quantity(1.1078e6, "N");
  EXPECT_EQ(q.first, "1108");
  EXPECT_EQ(q.second, "kN");
  EXPECT_EQ(report::fmt_quantity(2.534e8, "Pa").second, "GPa");
}

TEST(ReportPdfHtml, ExpectedTextPagesAndWellFormedHtml) {
  if (!have("pdftotext") || !have("pdfinfo")) GTEST_SKIP() << "poppler-utils (pdftotext, pdfinfo) not installed";
  const io::Result r = io::make_synthetic({.n_grains = 300});
  const std::string d = tmpdir("single");
  io::write_result_folder(d, r);
  render::render_result(r, d + "/images");  // full image set (starts its own Xvfb when DISPLAY is unset)
  const auto files = report::write_report(d, r, {"pdf", "html"});
  ASSERT_EQ(files.size(), 2u);
  const report::ReportModel m = report::build_model(r, d);
  EXPECT_EQ(m.figures.size(), 6u);  // force plot, rim-energy plot, energy map, three flow snapshots
  ASSERT_GE(m.plots.size(), 2u);    // both plots are drawn as vector graphics in the PDF
  EXPECT_EQ(m.figures[1].file, "images/rim_energy.png");
  EXPECT_EQ(m.figures[1].plot, 1);

  const std::string txt = run("pdftotext -layout " + d + "/report.pdf -");
  const std::string FP = report::fmt_number(r.summary.get("peak_force_N", 0) / 1e3);
  for (const std::string& s : {std::string("Verdict: PASS"), std::string("SYNTHETIC DATA"), std::string("peak force (first peak)"),
                              std::string("F_P"), std::string("F_S"), std::string("t_S"), std::string("t_H"),
                              std::string("alpha_sim"), std::string("Bugnion"), std::string("Kwan & Cheung"),
                              std::string("Utilisation and verdict"), std::string("Eq. 4.2"), std::string("Model limits"),
                              std::string("Solver resolution"), std::string("Conservation"), std::string("Run time"),
                              std::string("paper-net"), std::string("Figure 6."), std::string("Stretching energy of the stiffened rim band"), FP})
    EXPECT_NE(txt.find(s), std::string::npos) << "missing in PDF text: " << s;
  const std::string info = run("pdfinfo " + d + "/report.pdf");
  int pages = 0;
  const size_t p = info.find("Pages:");
  ASSERT_NE(p, std::string::npos);
  pages = std::atoi(info.c_str() + p + 6);
  const int written = report::write_pdf(m, d, d + "/again.pdf");
  EXPECT_EQ(pages, written);
  EXPECT_GE(pages, 5);   // title+tables (>= 2 pages), figures on their own pages (6 figures, 2-3 per page)
  EXPECT_LE(pages, 12);  // A4 layout, not runaway page breaks
  const std::string a4 = info.substr(info.find("Page size:"), 40);
  EXPECT_NE(a4.find("595.276 x 841.89"), std::string::npos) << a4;

  const std::string html = io::read_text_file(d + "/report.html");
  for (const auto& f : m.figures) {
    EXPECT_NE(html.find("src=\"" + f.file + "\""), std::string::npos) << f.file;
    EXPECT_TRUE(fs::exists(d + "/" + f.file)) << f.file;
  }
  EXPECT_NE(html.find("SYNTHETIC DATA"), std::string::npos);
  EXPECT_NE(html.find("Verdict: PASS"), std::string::npos);
  const bool xml = have("xmllint");
  if (xml) {
    EXPECT_EQ(std::system(("xmllint --noout " + d + "/report.html").c_str()), 0);
  }
  if (const char* keep = std::getenv("BD_KEEP_TEST_REPORT")) {
    fs::remove_all(keep);
    fs::copy(d, keep, fs::copy_options::recursive);
  }
  fs::remove_all(d);
  if (!xml) GTEST_SKIP() << "xmllint (libxml2-utils) not installed: HTML well-formedness not checked";
}

TEST(ReportHtml, EscapesTextAndRejectsBadTemplates) {
  io::Result r = io::make_synthetic({.n_grains = 10, .node_spacing_m = 0.5, .n_times = 50});
  r.meta.scene_name = "a<b>&c.toml";
  const report::ReportModel m = report::build_model(r, "/nonexistent");
  const std::string html = report::render_html(m, "<p>{{scene_name}}</p>");
  EXPECT_EQ(html, "<p>a&lt;b&gt;&amp;c.toml</p>");
  EXPECT_THROW(report::render_html(m, "{{#tables}} unclosed"), bd::InputError);
  EXPECT_THROW(report::write_report("/tmp", r, {"docx"}), bd::InputError);
}

// The model limits state the measured resolution error of the run's quality preset (numbers
// from docs/quality.md) and say nothing where the run names no preset.
TEST(ReportModel, LimitsStateThePresetsMeasuredError) {
  io::Result r = io::make_synthetic({.n_grains = 10, .node_spacing_m = 0.5, .n_times = 50});
  auto find = [](const report::ReportModel& m, const std::string& what) {
    for (const auto& l : m.limits)
      if (l.find(what) != std::string::npos) return true;
    return false;
  };
  for (auto& t : r.meta.labels)
    if (t.key == "quality") t.value = "draft";
  EXPECT_TRUE(find(report::build_model(r, "/nonexistent"), "Draft quality"));
  for (auto& t : r.meta.labels)
    if (t.key == "quality") t.value = "standard";
  const auto ms = report::build_model(r, "/nonexistent");
  EXPECT_TRUE(find(ms, "Standard quality"));
  EXPECT_FALSE(find(ms, "Draft quality"));
  for (auto& t : r.meta.labels)
    if (t.key == "quality") t.value = "";
  const auto mn = report::build_model(r, "/nonexistent");
  EXPECT_FALSE(find(mn, "quality:") || find(mn, "Draft quality") || find(mn, "Standard quality") ||
               find(mn, "Fine quality"));
}

TEST(ReportCompare, RanksByUtilisationAndWritesAllFiles) {
  io::Result a = io::make_synthetic({.n_grains = 10, .node_spacing_m = 0.5, .n_times = 200});
  io::Result b = a;
  b.meta.labels[0].value = "wire-150";
  b.summary.set("utilisation", 1.4, "1");
  b.verdict = "FAIL";
  for (auto& f : b.series.force_smoothed_N) f *= 1.3;
  a.summary.set("utilisation", 0.5, "1");
  const std::string d = tmpdir("compare");
  const auto files = report::write_comparison(d, {&b, &a}, {"wire-150", "paper-net"}, {"pdf", "html"});
  EXPECT_EQ(files.size(), 4u);
  const std::string csv = io::read_text_file(d + "/comparison.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  const report::ReportModel m = report::build_compare_model({&b, &a}, {"wire-150", "paper-net"});
  ASSERT_EQ(m.tables[0].rows.size(), 2u);
  EXPECT_EQ(m.tables[0].rows[0][1], "paper-net");  // smaller utilisation ranks first
  EXPECT_EQ(m.tables[0].rows[1][2], "FAIL");
  EXPECT_EQ(m.verdict, "1 of 2 pass");
  if (have("pdftotext")) {
    const std::string txt = run("pdftotext " + d + "/comparison.pdf -");
    EXPECT_NE(txt.find("Ranked summary"), std::string::npos);
    EXPECT_NE(txt.find("wire-150"), std::string::npos);
  }
  const bool xml = have("xmllint");
  if (xml) {
    EXPECT_EQ(std::system(("xmllint --noout " + d + "/comparison.html").c_str()), 0);
  }
  fs::remove_all(d);
  if (!xml) GTEST_SKIP() << "xmllint (libxml2-utils) not installed: HTML well-formedness not checked";
}

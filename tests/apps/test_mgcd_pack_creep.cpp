// The creep rule (run.creep_*): the rule itself on made-up rows against its definition, and
// mgcd-pack ending a run by it -- at the same step after a resume in another folder.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "creep.hpp"
#include "test_mgcd_pack_util.hpp"

namespace {

using mgcd::apps::CreepContext;
using mgcd::apps::HistorySample;
using mgcd::apps::creep_settled;
namespace fs = std::filesystem;

// The rule as the README states it, written the slow way: at the last row's step s, every row of
// [s (1 - w), s] is a settling row with phi > 0, there are at least three, the first is at most
// one interval after the window's start, max - min of their phi < tol, and the energy condition.
bool settled_by_definition(const std::vector<HistorySample>& rows, const mgcd::io::CreepRule& r,
                           const CreepContext& c) {
  const HistorySample& last = rows.back();
  const double s = static_cast<double>(last.step);
  if (!last.settling || last.step < c.growing_steps + c.settle_min_steps) return false;
  const double start = std::ceil(s * (1.0 - r.window));
  std::vector<double> phi;
  double first_step = -1.0;
  for (const HistorySample& h : rows) {
    if (static_cast<double>(h.step) < start) continue;
    if (first_step < 0.0) first_step = static_cast<double>(h.step);
    if (!h.settling || h.packing_density <= 0.0) return false;
    phi.push_back(h.packing_density);
  }
  if (phi.size() < 3 || first_step > start + static_cast<double>(c.history_interval)) return false;
  double lo = phi[0], hi = phi[0];
  for (double v : phi) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(hi - lo < r.phi_change)) return false;
  return r.ke_per_particle <= 0.0 ||
         last.kinetic_translational / static_cast<double>(c.particles) < r.ke_per_particle;
}

// A bed that grows for 1,000 steps, compacts as phi = 0.64 - 0.05 exp(-step / tau), and loses its
// translational energy as KE = 10 exp(-step / 2000); rows every 100 steps.
std::vector<HistorySample> compaction(double tau, std::uint64_t steps) {
  std::vector<HistorySample> rows;
  for (std::uint64_t k = 100; k <= steps; k += 100) {
    const double t = static_cast<double>(k);
    rows.push_back({k, k >= 1000, 10.0 * std::exp(-t / 2000.0),
                    k < 1000 ? 0.0 : 0.64 - 0.05 * std::exp(-t / tau)});
  }
  return rows;
}

// The first row at which a rule ends the run, by the rule and by the definition.
std::pair<std::uint64_t, std::uint64_t> first_end(const std::vector<HistorySample>& all,
                                                  const mgcd::io::CreepRule& r,
                                                  const CreepContext& c) {
  std::vector<HistorySample> rows;
  std::uint64_t by_rule = 0, by_definition = 0;
  for (const HistorySample& h : all) {
    rows.push_back(h);
    if (by_rule == 0 && creep_settled(rows, r, c)) by_rule = h.step;
    if (by_definition == 0 && settled_by_definition(rows, r, c)) by_definition = h.step;
  }
  return {by_rule, by_definition};
}

const CreepContext kContext{1000, 500, 100, 1000};

TEST(CreepRule, EndsWhereItsDefinitionSays) {
  for (double tau : {500.0, 3000.0, 20000.0})
    for (double tol : {0.01, 0.001, 0.0001})
      for (double window : {0.1, 0.2, 0.5})
        for (double ke : {0.0, 1e-6, 1e-5}) {
          const mgcd::io::CreepRule r{tol, window, ke};
          const auto [rule, definition] = first_end(compaction(tau, 200000), r, kContext);
          EXPECT_EQ(rule, definition) << "tau " << tau << " tol " << tol << " window " << window
                                      << " ke " << ke;
        }
  // A slow creep ends later than a fast one, and a tighter tolerance later than a loose one.
  const mgcd::io::CreepRule loose{0.001, 0.2, 0.0}, tight{0.0001, 0.2, 0.0};
  const std::uint64_t fast = first_end(compaction(500.0, 200000), loose, kContext).first;
  const std::uint64_t slow = first_end(compaction(5000.0, 200000), loose, kContext).first;
  const std::uint64_t slow_tight = first_end(compaction(5000.0, 200000), tight, kContext).first;
  EXPECT_GT(fast, 0u);
  EXPECT_GT(slow, fast);
  EXPECT_GT(slow_tight, slow);
}

TEST(CreepRule, NeedsItsWindowCoveredSettledAndMeasured) {
  const mgcd::io::CreepRule r{0.001, 0.2, 0.0};
  std::vector<HistorySample> flat;
  for (std::uint64_t k = 100; k <= 10000; k += 100) flat.push_back({k, true, 1.0, 0.6});
  EXPECT_TRUE(creep_settled(flat, r, kContext));
  EXPECT_FALSE(creep_settled(flat, mgcd::io::CreepRule{}, kContext)) << "off by default";
  // Rows missing at the window's start (a history that began after a resume elsewhere).
  std::vector<HistorySample> late(flat.end() - 10, flat.end());
  EXPECT_FALSE(creep_settled(late, r, kContext));
  // A growing row, or a bed still under the plane (phi = 0), inside the window.
  std::vector<HistorySample> grow = flat;
  grow[grow.size() - 5].settling = false;
  EXPECT_FALSE(creep_settled(grow, r, kContext));
  std::vector<HistorySample> low = flat;
  low[low.size() - 5].packing_density = 0.0;
  EXPECT_FALSE(creep_settled(low, r, kContext));
  // Too early in the settling stage, and too much energy.
  EXPECT_FALSE(creep_settled(flat, r, CreepContext{9800, 500, 100, 1000}));
  EXPECT_FALSE(creep_settled(flat, mgcd::io::CreepRule{0.001, 0.2, 1e-3}, kContext));
  EXPECT_TRUE(creep_settled(flat, mgcd::io::CreepRule{0.001, 0.2, 2e-3}, kContext));
  // The message says what held.
  const std::optional<std::string> why = creep_settled(flat, r, kContext);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("stopped creeping at step 10000"), std::string::npos) << *why;
  EXPECT_NE(why->find("steps 8000 .. 10000"), std::string::npos) << *why;
}

TEST(CreepRule, ReadsHistoryRows) {
  const HistorySample s = mgcd::apps::parse_history_sample(
      "4000,0.04,settling,1.5e-3,1.4e-3,1e-4,120,30,1e-5,0.002,0.612345,0.41,12,0.5,0");
  EXPECT_EQ(s.step, 4000u);
  EXPECT_TRUE(s.settling);
  EXPECT_EQ(s.kinetic_translational, 1.4e-3);
  EXPECT_EQ(s.packing_density, 0.612345);
  EXPECT_THROW((void)mgcd::apps::parse_history_sample("4000,0.04,settling"), std::invalid_argument);
  EXPECT_THROW((void)mgcd::apps::parse_history_sample("x,0,growing,1,1,0,0,0,0,0,0,0,0,0,0"),
               std::invalid_argument);
}

// 300 spheres of R = 5 cm: grows 20,000 steps, then settles; by about step 160,000 (3 s on one
// core) the top layer has stopped moving and the rule ends the run.
std::string creeping(const std::string& total, bool rule) {
  return "seed = 3\n[[species]]\nradius = 0.05\ncount = 300\n"
         "[run]\ngrowing_steps = 20000\ntotal_steps = " + total + "\n" +
         (rule ? "creep_phi_change = 0.002\ncreep_window = 0.25\n" : "") +
         "[measure]\nbelow_top = 0.1\n"
         "[output]\nframe_interval = 50000\ncheckpoint_interval = 10000\nprogress_interval = 0\n"
         "history_interval = 200\n";
}

mgcd::test::ProgramResult pack(const mgcd::test::ScratchDir& dir,
                               const std::vector<std::string>& args) {
  return mgcd::test::run_program(mgcd::test::kPack, args, dir.path());
}

TEST(MgcdPackCreep, TheRuleEndsTheRunAtTheSameStepAfterAResumeElsewhere) {
  mgcd::test::ScratchDir dir;
  mgcd::test::write_file(dir / "rule.toml", creeping("300000", true));
  const fs::path a = dir / "a", b = dir / "b", c = dir / "c";
  auto r = pack(dir, {(dir / "rule.toml").string(), "--out", a.string(), "--threads", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json whole = mgcd::test::read_json(a / "summary.json");
  ASSERT_EQ(whole["end"], "settled") << whole.dump();
  const int steps = whole["steps"].get<int>();
  EXPECT_GT(steps, 40000);
  // The resume below lands inside the window that ended the run (its last quarter of the steps),
  // so the rows carried over from the first part's folder decide.
  const int part = (steps - steps / 8) / 200 * 200;
  ASSERT_LT(0.75 * steps, part) << steps;
  mgcd::test::write_file(dir / "part.toml", creeping(std::to_string(part), false));
  EXPECT_NE(whole["end_message"].get<std::string>().find("stopped creeping"), std::string::npos);
  const auto rows = mgcd::test::read_csv_rows(a / "history.csv");
  EXPECT_EQ(rows.back()[0], std::to_string(steps));
  // The first `part` steps without the rule, then resumed under it into another folder (at
  // another thread count): the same end, state and history.
  ASSERT_EQ(pack(dir, {(dir / "part.toml").string(), "--out", b.string()}).exit_code, 0);
  r = pack(dir, {(dir / "rule.toml").string(), "--resume", (b / "checkpoint.bin").string(),
                 "--out", c.string(), "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json resumed = mgcd::test::read_json(c / "summary.json");
  EXPECT_EQ(resumed["steps"], steps);
  EXPECT_EQ(resumed["state_hash"], whole["state_hash"]);
  EXPECT_EQ(resumed["end_message"], whole["end_message"]);
  EXPECT_EQ(mgcd::test::read_csv_rows(c / "history.csv"), rows);
}

}  // namespace

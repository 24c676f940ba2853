// ParaView output read back with VTK's own readers: every array of a frame equals the state it
// was taken from, the .pvd lists exactly the complete frames with their simulated times (also
// when a frame fails), background writing writes the snapshot and not the live state, the box
// and contact-network files, resume of a series, grid levels and the level JSON.

#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../common/dem_scenes.hpp"
#include "mgcd/dem/initial_state.hpp"
#include "mgcd/dem/measures.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/io/error.hpp"
#include "mgcd/io/vtk_series.hpp"
#include "scratch_dir.hpp"

namespace {
namespace fs = std::filesystem;
using mgcd::dem::ContactRecord;
using mgcd::dem::DemParams;
using mgcd::dem::Simulation;
using mgcd::dem::Vec3d;
using mgcd::io::SeriesOptions;
using mgcd::io::VtuSeries;
using mgcd::test::ScratchDir;

// 20 spheres of 2.5 cm and 150 of 1 cm grown in the paper's box while moving down, then
// settling: the bed touches the wall and crosses the periodic sides. The level plan is the
// geometric one, which gives a bimodal bed the paper's two levels.
DemParams params() {
  DemParams p;
  p.mu_pp = 0.3;
  p.skin = 0.002;
  p.growing_steps = 4000;
  p.total_steps = 100000;
  return p;
}

Simulation make_sim() {
  mgcd::dem::InitialState s =
      mgcd::testing::moving_binary_bed(20, 0.025, 150, 0.01, 5, 9, {-0.3, 0.3}, {-1.0, -0.5});
  mgcd::dem::SimulationOptions options;
  options.detector.plan.cost_model = false;
  return Simulation(params(), std::move(s), options);
}

// What a frame must hold, taken from the simulation when the frame was requested.
struct Expected {
  std::uint64_t step = 0;
  double time = 0.0;
  std::vector<Vec3d> position, velocity, omega, force;
  std::vector<double> radius;
  std::vector<std::int64_t> id;
  std::vector<std::uint32_t> type, coordination;
  std::vector<std::uint8_t> level;
};

Expected expect_of(const Simulation& sim) {
  const auto& p = sim.particles();
  Expected e;
  e.step = sim.step_count();
  e.time = sim.time();
  e.position = p.position;
  e.velocity = p.velocity;
  e.omega = p.omega;
  e.force = p.force;
  e.radius = p.radius;
  for (auto v : p.id) e.id.push_back(static_cast<std::int64_t>(v));
  e.type = p.species;
  e.coordination = sim.coordination();
  sim.native_levels(e.level);
  return e;
}

vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const fs::path& file) {
  vtkNew<vtkXMLUnstructuredGridReader> r;
  r->SetFileName(file.c_str());
  r->Update();
  EXPECT_EQ(r->GetErrorCode(), 0) << file;
  vtkSmartPointer<vtkUnstructuredGrid> g = r->GetOutput();
  EXPECT_NE(g, nullptr) << file;
  return g;
}

// The array `name` of `data` has VTK type `type`, `comps` components, and exactly the bytes of
// `want`.
template <class T>
void expect_array(vtkFieldData* data, const char* name, int type, int comps,
                  const std::vector<T>& want) {
  SCOPED_TRACE(name);
  vtkDataArray* a = data->GetArray(name);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->GetDataType(), type);
  EXPECT_EQ(a->GetNumberOfComponents(), comps);
  ASSERT_EQ(static_cast<std::size_t>(a->GetNumberOfTuples() * comps) * a->GetDataTypeSize(),
            want.size() * sizeof(T));
  if (!want.empty()) {
    EXPECT_EQ(std::memcmp(a->GetVoidPointer(0), want.data(), want.size() * sizeof(T)), 0);
  }
}

double field_value(vtkUnstructuredGrid* g, const char* name) {
  vtkDataArray* a = g->GetFieldData()->GetArray(name);
  EXPECT_NE(a, nullptr) << name;
  return a ? a->GetTuple1(0) : std::nan("");
}

void expect_frame(const fs::path& file, const Expected& e) {
  SCOPED_TRACE(file.string());
  auto g = read_vtu(file);
  ASSERT_NE(g, nullptr);
  const std::size_t n = e.position.size();
  ASSERT_EQ(static_cast<std::size_t>(g->GetNumberOfPoints()), n);
  ASSERT_EQ(static_cast<std::size_t>(g->GetNumberOfCells()), n);
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c) ASSERT_EQ(g->GetCellType(c), VTK_VERTEX);
  ASSERT_EQ(g->GetPoints()->GetDataType(), VTK_DOUBLE);
  EXPECT_EQ(std::memcmp(g->GetPoints()->GetVoidPointer(0), e.position.data(), n * sizeof(Vec3d)),
            0);
  vtkPointData* pd = g->GetPointData();
  expect_array(pd, "id", VTK_TYPE_INT64, 1, e.id);
  expect_array(pd, "radius", VTK_DOUBLE, 1, e.radius);
  expect_array(pd, "type", VTK_TYPE_UINT32, 1, e.type);
  expect_array(pd, "velocity", VTK_DOUBLE, 3, e.velocity);
  expect_array(pd, "omega", VTK_DOUBLE, 3, e.omega);
  expect_array(pd, "force", VTK_DOUBLE, 3, e.force);
  expect_array(pd, "coordination", VTK_TYPE_UINT32, 1, e.coordination);
  expect_array(pd, "grid_level", VTK_UNSIGNED_CHAR, 1, e.level);
  EXPECT_EQ(field_value(g, "TimeValue"), e.time);
  EXPECT_EQ(field_value(g, "step"), static_cast<double>(e.step));
}

struct PvdEntry {
  double time;
  std::string file;
};

// The collection parsed with VTK's XML parser (independent of mgcd's read_pvd).
std::vector<PvdEntry> parse_pvd(const fs::path& file) {
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(file.c_str());
  EXPECT_EQ(parser->Parse(), 1) << file;
  vtkXMLDataElement* root = parser->GetRootElement();
  std::vector<PvdEntry> out;
  if (root == nullptr) return out;
  EXPECT_STREQ(root->GetName(), "VTKFile");
  EXPECT_STREQ(root->GetAttribute("type"), "Collection");
  vtkXMLDataElement* coll = root->FindNestedElementWithName("Collection");
  EXPECT_NE(coll, nullptr);
  if (coll == nullptr) return out;
  for (int k = 0; k < coll->GetNumberOfNestedElements(); ++k) {
    vtkXMLDataElement* d = coll->GetNestedElement(k);
    EXPECT_STREQ(d->GetName(), "DataSet");
    double t = 0.0;
    EXPECT_EQ(d->GetScalarAttribute("timestep", t), 1);
    out.push_back({t, d->GetAttribute("file")});
  }
  return out;
}

// Entries of `dir` whose names start with a dot: temporary files of unfinished writes.
std::size_t temporaries(const fs::path& dir) {
  std::size_t k = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    k += e.path().filename().string().starts_with(".");
  return k;
}

// A built bed, shared: a 4 x 4 layer of 2.5 cm spheres filling the periodic cross-section on
// the wall, a 1 cm sphere on each, a 10 x 10 layer of 1 cm spheres above, all slightly
// overlapping their neighbours, stepped a little under gravity: wall contacts, contacts across
// both periodic sides, coordination up to 6, and two multigrid levels.
Simulation make_bed() {
  constexpr double kBig = 0.025, kSmall = 0.01, kGap = 1e-4;
  const double pitch = 2 * kBig - kGap;
  mgcd::dem::InitialState s;
  s.box = {4 * pitch, 4 * pitch, 0.4};
  auto add = [&](double x, double y, double z, double r, std::uint32_t species) {
    s.position.emplace_back(x, y, z);
    s.radius.push_back(r);
    s.species.push_back(species);
  };
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      // Resting contacts (about the gravity load's overlap) with the wall and the small one.
      const double x = (i + 0.5) * pitch, y = (j + 0.5) * pitch, z = kBig - 1e-6;
      add(x, y, z, kBig, 0);
      add(x, y, z + kBig + kSmall - 1e-7, kSmall, 1);
    }
  const double small_pitch = s.box.lx / 10;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      add((i + 0.25) * small_pitch, (j + 0.25) * small_pitch, 0.12, kSmall, 1);
  DemParams p = params();
  p.growing_steps = 0;
  mgcd::dem::SimulationOptions options;
  options.detector.plan.cost_model = false;
  return Simulation(p, std::move(s), options);
}

class SeriesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim_ = new Simulation(make_bed());
    const auto st = sim_->run(300);
    ASSERT_TRUE(st.ok()) << st.message;
  }
  static void TearDownTestSuite() {
    delete sim_;
    sim_ = nullptr;
  }
  static Simulation* sim_;
  ScratchDir dir_;
};
Simulation* SeriesTest::sim_ = nullptr;

TEST_F(SeriesTest, FrameHoldsEveryArrayOfTheState) {
  const Expected e = expect_of(*sim_);
  {
    VtuSeries series(dir_.path(), sim_->box());
    series.write_frame(*sim_);
    series.flush();
    EXPECT_EQ(series.frames_written(), 1u);
  }
  expect_frame(dir_ / "frames/frame_000000.vtu", e);
  // The arrays are not trivial: contacts, wall contacts and two levels are present.
  std::uint32_t most = 0;
  for (auto c : e.coordination) most = std::max(most, c);
  EXPECT_GE(most, 3u);
  EXPECT_NE(std::find(e.level.begin(), e.level.end(), 1), e.level.end());
  EXPECT_NE(std::find(e.level.begin(), e.level.end(), 0), e.level.end());
}

TEST_F(SeriesTest, FrameIsAppendedRawLz4WithUInt64Headers) {
  {
    VtuSeries series(dir_.path(), sim_->box());
    series.write_frame(*sim_);
  }  // the destructor waits for the frame
  std::ifstream in(dir_ / "frames/frame_000000.vtu", std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  EXPECT_NE(head.find("compressor=\"vtkLZ4DataCompressor\""), std::string::npos) << head;
  EXPECT_NE(head.find("header_type=\"UInt64\""), std::string::npos);
  EXPECT_NE(head.find("format=\"appended\""), std::string::npos);
  EXPECT_NE(head.find("<AppendedData encoding=\"raw\">"), std::string::npos);
  EXPECT_EQ(head.find("format=\"binary\""), std::string::npos);
  EXPECT_EQ(head.find("format=\"ascii\""), std::string::npos);
}

TEST(VtuSeries, PvdListsEachCompleteFrameWithItsTime) {
  Simulation sim = make_sim();
  ScratchDir dir;
  VtuSeries series(dir.path(), sim.box());
  // A fresh series starts with an empty, valid collection.
  EXPECT_TRUE(parse_pvd(dir / "series.pvd").empty());
  std::vector<Expected> kept;
  for (int f = 0; f < 5; ++f) {
    ASSERT_TRUE(sim.run(37).ok());
    kept.push_back(expect_of(sim));
    series.write_frame(sim);
    series.flush();
    // After every frame: the collection lists exactly the frames so far, each complete.
    const auto entries = parse_pvd(dir / "series.pvd");
    ASSERT_EQ(entries.size(), kept.size());
    EXPECT_EQ(series.frames_written(), kept.size());
    for (std::size_t k = 0; k < entries.size(); ++k) {
      EXPECT_EQ(entries[k].time, kept[k].time);
      char name[64];
      std::snprintf(name, sizeof name, "frames/frame_%06zu.vtu", k);
      EXPECT_EQ(entries[k].file, name);
      ASSERT_TRUE(fs::exists(dir / entries[k].file));
    }
    expect_frame(dir / entries.back().file, kept.back());
    EXPECT_EQ(temporaries(dir.path()), 0u);
  }
  // Times are the real simulated times, strictly increasing.
  EXPECT_EQ(kept[2].time, 111 * params().dt);
}

TEST(VtuSeries, AFailedFrameIsNotListedAndIsReportedOnce) {
  Simulation sim = make_sim();
  ScratchDir dir;
  VtuSeries series(dir.path(), sim.box());
  series.write_frame(sim);
  series.flush();
  // Frame 1 cannot be moved into place: a folder sits where its file would go.
  fs::create_directories(dir / "frames/frame_000001.vtu/blocker");
  ASSERT_TRUE(sim.run(10).ok());
  series.write_frame(sim);
  EXPECT_THROW(series.flush(), mgcd::io::Error);
  EXPECT_EQ(series.frames_written(), 1u);
  auto entries = parse_pvd(dir / "series.pvd");
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].file, "frames/frame_000000.vtu");
  EXPECT_EQ(temporaries(dir.path()), 0u);
  // Reported once: the series goes on with the next frame.
  EXPECT_NO_THROW(series.flush());
  ASSERT_TRUE(sim.run(10).ok());
  const Expected e = expect_of(sim);
  series.write_frame(sim);
  series.flush();
  entries = parse_pvd(dir / "series.pvd");
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[1].file, "frames/frame_000002.vtu");
  EXPECT_EQ(entries[1].time, e.time);
  expect_frame(dir / entries[1].file, e);
  // A failure seen by write_frame instead of flush: thrown there, and that frame is skipped.
  fs::create_directories(dir / "frames/frame_000003.vtu/blocker");
  series.write_frame(sim);
  ASSERT_TRUE(sim.run(5).ok());
  EXPECT_THROW(series.write_frame(sim), mgcd::io::Error);
  series.flush();
  EXPECT_EQ(parse_pvd(dir / "series.pvd").size(), 2u);
}

TEST(VtuSeries, DestructorWaitsAndReportsAnUnreportedFailure) {
  Simulation sim = make_sim();
  ScratchDir dir;
  testing::internal::CaptureStderr();
  {
    VtuSeries series(dir.path(), sim.box());
    series.write_frame(sim);
    fs::create_directories(dir / "frames/frame_000001.vtu/blocker");
    ASSERT_TRUE(sim.run(3).ok());
    series.write_frame(sim);
  }  // frame 0 was written, frame 1 failed: the destructor waits, then says so
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("was not written"), std::string::npos) << err;
  EXPECT_NE(err.find("frame_000001.vtu"), std::string::npos) << err;
  const auto entries = parse_pvd(dir / "series.pvd");
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_TRUE(fs::exists(dir / entries[0].file));
}

TEST(VtuSeries, BackgroundWritesMatchTheSnapshots) {
  Simulation sim = make_sim();
  ScratchDir dir;
  std::vector<Expected> kept;
  {
    VtuSeries series(dir.path(), sim.box(), SeriesOptions{.contacts = true});
    for (int f = 0; f < 6; ++f) {
      kept.push_back(expect_of(sim));
      series.write_frame(sim);  // returns at once; the state changes under the writer
      ASSERT_TRUE(sim.run(25).ok());
    }
  }
  const auto entries = parse_pvd(dir / "series.pvd");
  ASSERT_EQ(entries.size(), kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k) {
    EXPECT_EQ(entries[k].time, kept[k].time);
    expect_frame(dir / entries[k].file, kept[k]);
  }
  EXPECT_EQ(parse_pvd(dir / "contacts.pvd").size(), kept.size());
}

TEST_F(SeriesTest, BoxFileIsTheBox) {
  const mgcd::dem::PackingBox box{0.3, 0.4, 0.9};
  VtuSeries series(dir_.path(), box);
  auto g = read_vtu(dir_ / "box.vtu");
  ASSERT_EQ(g->GetNumberOfPoints(), 8);
  ASSERT_EQ(g->GetNumberOfCells(), 1);
  EXPECT_EQ(g->GetCellType(0), VTK_HEXAHEDRON);
  double b[6];
  g->GetBounds(b);
  EXPECT_EQ(b[0], 0.0);
  EXPECT_EQ(b[1], 0.3);
  EXPECT_EQ(b[2], 0.0);
  EXPECT_EQ(b[3], 0.4);
  EXPECT_EQ(b[4], 0.0);
  EXPECT_EQ(b[5], 0.9);
  EXPECT_EQ(field_value(g, "lx"), 0.3);
  EXPECT_EQ(field_value(g, "ly"), 0.4);
  EXPECT_EQ(field_value(g, "height"), 0.9);
}

TEST_F(SeriesTest, ContactLinesGoToTheNearestImageAndCarryTheForces) {
  const std::vector<ContactRecord> contacts = sim_->contacts();
  {
    VtuSeries series(dir_.path(), sim_->box(), SeriesOptions{.contacts = true});
    series.write_frame(*sim_);
  }
  const auto entries = parse_pvd(dir_ / "contacts.pvd");
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].file, "contacts/contacts_000000.vtu");
  EXPECT_EQ(entries[0].time, sim_->time());
  auto g = read_vtu(dir_ / entries[0].file);
  ASSERT_EQ(static_cast<std::size_t>(g->GetNumberOfCells()), contacts.size());
  EXPECT_EQ(field_value(g, "TimeValue"), sim_->time());
  vtkCellData* cd = g->GetCellData();
  vtkDataArray* fn = cd->GetArray("normal_force");
  vtkDataArray* ov = cd->GetArray("overlap");
  vtkDataArray* ii = cd->GetArray("id_i");
  vtkDataArray* jj = cd->GetArray("id_j");
  ASSERT_TRUE(fn && ov && ii && jj);
  const auto& p = sim_->particles();
  std::size_t wall = 0, across = 0;
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const ContactRecord& r = contacts[c];
    const auto id = static_cast<vtkIdType>(c);
    ASSERT_EQ(g->GetCellType(id), VTK_LINE);
    vtkIdType npts;
    const vtkIdType* pts;
    g->GetCellPoints(id, npts, pts);
    ASSERT_EQ(npts, 2);
    Vec3d a, b;
    g->GetPoint(pts[0], a.data());
    g->GetPoint(pts[1], b.data());
    EXPECT_EQ(a, p.position[r.i]);
    EXPECT_EQ(fn->GetTuple1(id), r.normal_force);
    EXPECT_EQ(ov->GetTuple1(id), r.overlap);
    EXPECT_EQ(ii->GetTuple1(id), static_cast<double>(p.id[r.i]));
    if (r.j == ContactRecord::kWall) {
      ++wall;
      EXPECT_EQ(b, Vec3d(a.x(), a.y(), 0.0));
      EXPECT_EQ(jj->GetTuple1(id), -1.0);
      continue;
    }
    across += r.shift[0] != 0 || r.shift[1] != 0;
    EXPECT_EQ(jj->GetTuple1(id), static_cast<double>(p.id[r.j]));
    // The line is the branch vector of the contact: as long as the centres' distance.
    EXPECT_NEAR((a - b).norm(), p.radius[r.i] + p.radius[r.j] - r.overlap, 1e-12);
  }
  EXPECT_GT(wall, 0u);
  EXPECT_GT(across, 0u) << "the scene must have contacts across a periodic side";
  EXPECT_GT(contacts.size(), wall + across);
}

TEST(VtuSeries, ResumeKeepsTheEarlierFramesAndSupersedesTheRest) {
  Simulation sim = make_sim();
  ScratchDir dir;
  std::vector<double> times;
  Simulation at_two = make_sim();
  {
    VtuSeries series(dir.path(), sim.box(), SeriesOptions{.contacts = true});
    for (int f = 0; f < 4; ++f) {
      ASSERT_TRUE(sim.run(20).ok());
      times.push_back(sim.time());
      series.write_frame(sim);
    }
  }
  // The run is resumed from a checkpoint taken at the time of frame 2 (step 60) and its next
  // frame is at that step again: frames 0 and 1 stay, 2 and 3 are superseded.
  ASSERT_TRUE(at_two.run(60).ok());
  const Expected e = expect_of(at_two);
  {
    VtuSeries series(dir.path(), at_two.box(), SeriesOptions{.contacts = true, .resume = true});
    EXPECT_EQ(series.frames_written(), 4u);
    series.write_frame(at_two);
    series.flush();
    EXPECT_EQ(series.frames_written(), 3u);
  }
  for (const char* pvd : {"series.pvd", "contacts.pvd"}) {
    const auto entries = parse_pvd(dir / pvd);
    ASSERT_EQ(entries.size(), 3u) << pvd;
    EXPECT_EQ(entries[0].time, times[0]);
    EXPECT_EQ(entries[1].time, times[1]);
    EXPECT_EQ(entries[2].time, e.time);
  }
  expect_frame(dir / "frames/frame_000002.vtu", e);
  // A fresh (non-resume) series in the same folder starts an empty collection.
  VtuSeries fresh(dir.path(), sim.box());
  EXPECT_TRUE(parse_pvd(dir / "series.pvd").empty());
  EXPECT_EQ(fresh.frames_written(), 0u);
}

TEST_F(SeriesTest, GridLevelIsTheDetectorsNativeLevel) {
  const auto& levels = sim_->detect_stats().levels;
  ASSERT_EQ(levels.size(), 2u) << "a bimodal bed has the paper's two levels";
  std::vector<std::uint8_t> got;
  sim_->native_levels(got);
  // Each level's native count, as the detector reported it.
  std::vector<std::size_t> natives(levels.size(), 0);
  for (auto l : got) ++natives.at(l);
  for (std::size_t m = 0; m < levels.size(); ++m) EXPECT_EQ(natives[m], levels[m].native) << m;
  // The big spheres (species 0) are on the coarse level, the small ones on the fine one.
  const auto& p = sim_->particles();
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(got[i], p.species[i] == 0 ? 0 : 1) << i;
}

TEST_F(SeriesTest, GridLevelIsRightInTheFirstFrameAfterAResume) {
  std::vector<std::uint8_t> before, after;
  sim_->native_levels(before);
  // A run resumed from this state has not built its list yet: the levels are the last build's.
  mgcd::dem::SimulationOptions options;
  options.detector.plan.cost_model = false;
  const Simulation resumed(sim_->params(), sim_->state(), options);
  resumed.native_levels(after);
  EXPECT_EQ(after, before);
  EXPECT_EQ(resumed.detect_stats().levels.size(), 2u);
  const fs::path dir = dir_ / "resumed";
  {
    VtuSeries series(dir, resumed.box());
    series.write_frame(resumed);
    series.flush();
  }
  const Expected e = expect_of(resumed);
  EXPECT_EQ(e.level, before);
  expect_frame(dir / "frames/frame_000000.vtu", e);
}

TEST_F(SeriesTest, LevelsJsonListsEveryLevel) {
  const auto& stats = sim_->detect_stats();
  mgcd::io::write_levels_json(dir_ / "levels.json", stats, false);
  std::ifstream in(dir_ / "levels.json");
  const auto doc = nlohmann::json::parse(in);
  ASSERT_EQ(doc["levels"].size(), stats.levels.size());
  for (std::size_t m = 0; m < stats.levels.size(); ++m) {
    EXPECT_EQ(doc["levels"][m]["cell_size"].get<double>(), stats.levels[m].cell_size);
    EXPECT_EQ(doc["levels"][m]["native"].get<std::size_t>(), stats.levels[m].native);
    EXPECT_EQ(doc["levels"][m]["target"].get<std::size_t>(), stats.levels[m].target);
    EXPECT_EQ(doc["levels"][m]["cell_edge"].size(), 3u);
  }
  EXPECT_EQ(doc["n"].get<std::size_t>(), sim_->particles().size());
  EXPECT_THROW(mgcd::io::write_levels_json(dir_ / "levels.json", stats, false), mgcd::io::Error);
}

TEST(Pvd, RoundTripsTimesAndNamesAndRefusesMalformedFiles) {
  ScratchDir dir;
  const std::vector<mgcd::io::SeriesEntry> entries{
      {0.0, "frames/a.vtu"}, {1e-5 * 3, "frames/b&c.vtu"}, {0.1 + 0.2, "x/\"q\".vtu"}};
  mgcd::io::write_pvd(dir / "s.pvd", entries);
  const auto back = mgcd::io::read_pvd(dir / "s.pvd");
  ASSERT_EQ(back.size(), entries.size());
  for (std::size_t k = 0; k < back.size(); ++k) {
    EXPECT_EQ(back[k].time, entries[k].time);  // bitwise: shortest round-trip text
    EXPECT_EQ(back[k].file, entries[k].file);
  }
  EXPECT_EQ(parse_pvd(dir / "s.pvd")[1].file, "frames/b&c.vtu");
  auto error_of = [&](const std::string& text) {
    mgcd::test::write_file(dir / "bad.pvd", text);
    try {
      (void)mgcd::io::read_pvd(dir / "bad.pvd");
    } catch (const mgcd::io::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("<VTKFile type=\"UnstructuredGrid\"></VTKFile>").find("not a VTK collection"),
            std::string::npos);
  EXPECT_NE(error_of("<VTKFile type=\"Collection\">\n<Collection>\n<DataSet file=\"a\"/>\n"
                     "</Collection></VTKFile>")
                .find("line 3"),
            std::string::npos);
  EXPECT_NE(error_of("<VTKFile type=\"Collection\"><Collection><DataSet timestep=\"x1\" "
                     "file=\"a\"/></Collection></VTKFile>")
                .find("not a number"),
            std::string::npos);
  EXPECT_NE(error_of("<VTKFile type=\"Collection\"><Collection><DataSet timestep=\"1\" "
                     "file=\"a\"/>")
                .find("truncated"),
            std::string::npos);
  EXPECT_THROW((void)mgcd::io::read_pvd(dir / "none.pvd"), mgcd::io::Error);
}

// Found by fuzzing (tests/fuzz/fuzz_pvd.cpp): a DataSet with file="" or a timestep of "nan" or
// "inf" was listed; a resumed run would then compare frame times with NaN.
TEST(Pvd, EmptyFileNamesAndNonFiniteTimesAreRefused) {
  auto error_of = [](const std::string& dataset) {
    try {
      (void)mgcd::io::parse_pvd(
          "<VTKFile type=\"Collection\"><Collection>\n" + dataset + "\n</Collection></VTKFile>",
          "s.pvd");
    } catch (const mgcd::io::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("<DataSet timestep=\"0\" file=\"\"/>")
                .find("'s.pvd' line 2: a DataSet's file is empty"),
            std::string::npos);
  EXPECT_NE(error_of("<DataSet timestep=\"nan\" file=\"a.vtu\"/>")
                .find("line 2: timestep \"nan\" is not finite"),
            std::string::npos);
  EXPECT_NE(error_of("<DataSet timestep=\"-inf\" file=\"a.vtu\"/>").find("is not finite"),
            std::string::npos);
  EXPECT_EQ(error_of("<DataSet timestep=\"1e-5\" file=\"a.vtu\"/>"), "");
}

}  // namespace

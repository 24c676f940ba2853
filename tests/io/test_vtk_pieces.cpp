// A frame written as pieces (a run over MPI ranks: each rank its owned particles, rank 0 the
// .pvtu and the collections), read back with VTK's parallel reader: the same points, arrays
// and contact network as the whole frame of the same state, every piece named once, the
// collections listing the .pvtu; a series of pieces resumes like a series of whole frames.
// One process plays every rank here (the pieces are split by an owned mask).

#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <map>
#include <numeric>
#include <string>
#include <tuple>
#include <vector>

#include "../common/dem_scenes.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/io/error.hpp"
#include "mgcd/io/vtk_series.hpp"
#include "scratch_dir.hpp"

namespace {
namespace fs = std::filesystem;
using mgcd::dem::Simulation;
using mgcd::io::SeriesOptions;
using mgcd::io::VtuSeries;
using mgcd::test::ScratchDir;

// 30 spheres of 2.5 cm and 200 of 1 cm with friction, grown while moving down: contacts
// between spheres and with the wall.
Simulation make_sim() {
  mgcd::dem::DemParams p;
  p.mu_pp = 0.3;
  p.skin = 0.002;
  p.growing_steps = 2000;
  p.total_steps = 100000;
  Simulation sim(p, mgcd::testing::moving_binary_bed(30, 0.025, 200, 0.01, 5, 9, {-0.3, 0.3},
                                                     {-1.0, -0.5}));
  const auto st = sim.run(2600);
  EXPECT_TRUE(st.ok()) << st.message;
  return sim;
}

template <class Reader>
vtkSmartPointer<vtkUnstructuredGrid> read(const fs::path& file) {
  vtkNew<Reader> r;
  r->SetFileName(file.c_str());
  r->Update();
  EXPECT_EQ(r->GetErrorCode(), 0) << file;
  vtkSmartPointer<vtkUnstructuredGrid> g = r->GetOutput();
  return g;
}

// The tuples of array `name` of `data`, as doubles, in the order `order` gives.
std::vector<std::vector<double>> tuples(vtkDataArray* a, const std::vector<vtkIdType>& order) {
  std::vector<std::vector<double>> out;
  if (a == nullptr) return out;
  for (vtkIdType k : order) {
    std::vector<double> t(static_cast<std::size_t>(a->GetNumberOfComponents()));
    a->GetTuple(k, t.data());
    out.push_back(std::move(t));
  }
  return out;
}

// Point indices sorted by the id array.
std::vector<vtkIdType> by_id(vtkUnstructuredGrid* g) {
  vtkDataArray* id = g->GetPointData()->GetArray("id");
  std::vector<vtkIdType> order(static_cast<std::size_t>(g->GetNumberOfPoints()));
  std::iota(order.begin(), order.end(), vtkIdType{0});
  std::sort(order.begin(), order.end(),
            [id](vtkIdType a, vtkIdType b) { return id->GetTuple1(a) < id->GetTuple1(b); });
  return order;
}

// A contact line as (id_i, id_j) -> (both ends, normal force, overlap).
using ContactKey = std::pair<double, double>;
std::map<ContactKey, std::vector<double>> contact_lines(vtkUnstructuredGrid* g) {
  std::map<ContactKey, std::vector<double>> out;
  vtkCellData* cd = g->GetCellData();
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c) {
    std::vector<double> v;
    for (vtkIdType e = 0; e < 2; ++e) {
      const double* x = g->GetPoint(g->GetCell(c)->GetPointId(e));
      v.insert(v.end(), x, x + 3);
    }
    v.push_back(cd->GetArray("normal_force")->GetTuple1(c));
    v.push_back(cd->GetArray("overlap")->GetTuple1(c));
    out[{cd->GetArray("id_i")->GetTuple1(c), cd->GetArray("id_j")->GetTuple1(c)}] = v;
  }
  return out;
}

// Slot k is piece (k * 7 + k / 5) % pieces's: a split that scatters neighbours over pieces.
std::vector<std::vector<std::uint8_t>> split(std::size_t n, int pieces) {
  std::vector<std::vector<std::uint8_t>> owned(static_cast<std::size_t>(pieces),
                                               std::vector<std::uint8_t>(n, 0));
  for (std::size_t k = 0; k < n; ++k) owned[(k * 7 + k / 5) % static_cast<std::size_t>(pieces)][k] = 1;
  return owned;
}

void write_pieces(const fs::path& dir, const Simulation& sim, int pieces, bool resume) {
  const auto owned = split(sim.particles().size(), pieces);
  std::vector<std::unique_ptr<VtuSeries>> ranks;
  for (int r = 0; r < pieces; ++r)
    ranks.push_back(std::make_unique<VtuSeries>(
        dir, sim.box(),
        SeriesOptions{.contacts = true, .resume = resume, .piece = r, .pieces = pieces}));
  for (int r = 0; r < pieces; ++r) ranks[static_cast<std::size_t>(r)]->write_piece(sim, owned[static_cast<std::size_t>(r)]);
  for (int r = pieces - 1; r >= 0; --r) ranks[static_cast<std::size_t>(r)]->list_pieces();
}

TEST(VtuPieces, ReadBackAsTheWholeFrame) {
  const Simulation sim = make_sim();
  ScratchDir dir;
  {
    VtuSeries whole(dir / "whole", sim.box(), SeriesOptions{.contacts = true});
    whole.write_frame(sim);
    whole.flush();
  }
  write_pieces(dir / "pieces", sim, 3, false);
  EXPECT_TRUE(fs::exists(dir / "pieces/box.vtu"));
  const auto entries = mgcd::io::read_pvd(dir / "pieces/series.pvd");
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].file, "frames/frame_000000.pvtu");
  EXPECT_EQ(entries[0].time, sim.time());
  for (int r = 0; r < 3; ++r)
    EXPECT_TRUE(fs::exists(dir / "pieces/frames" / ("frame_000000_r" + std::to_string(r) + ".vtu")));

  auto w = read<vtkXMLUnstructuredGridReader>(dir / "whole/frames/frame_000000.vtu");
  auto p = read<vtkXMLPUnstructuredGridReader>(dir / "pieces/frames/frame_000000.pvtu");
  ASSERT_EQ(p->GetNumberOfPoints(), w->GetNumberOfPoints());
  ASSERT_EQ(p->GetNumberOfCells(), w->GetNumberOfCells());
  const auto wo = by_id(w), po = by_id(p);
  EXPECT_EQ(tuples(p->GetPoints()->GetData(), po), tuples(w->GetPoints()->GetData(), wo));
  for (const char* name : {"id", "radius", "type", "velocity", "omega", "force", "coordination",
                           "grid_level"}) {
    SCOPED_TRACE(name);
    vtkDataArray* a = p->GetPointData()->GetArray(name);
    ASSERT_NE(a, nullptr) << "the .pvtu declares every array of the pieces";
    EXPECT_EQ(a->GetDataType(), w->GetPointData()->GetArray(name)->GetDataType());
    EXPECT_EQ(tuples(a, po), tuples(w->GetPointData()->GetArray(name), wo));
  }

  const auto wc = contact_lines(read<vtkXMLUnstructuredGridReader>(
      dir / "whole/contacts/contacts_000000.vtu"));
  const auto pc = contact_lines(read<vtkXMLPUnstructuredGridReader>(
      dir / "pieces/contacts/contacts_000000.pvtu"));
  EXPECT_GE(wc.size(), 10u);
  std::size_t wall = 0;
  for (const auto& [ids, line] : wc) wall += ids.second < 0 ? 1 : 0;
  EXPECT_GT(wall, 0u);
  EXPECT_GT(wc.size(), wall);
  EXPECT_EQ(pc, wc) << "every contact once, in the piece of its i-end, partners from any piece";
  EXPECT_EQ(mgcd::io::read_pvd(dir / "pieces/contacts.pvd").size(), 1u);
}

TEST(VtuPieces, OnlyPieceZeroWritesTheSharedFiles) {
  const Simulation sim = make_sim();
  ScratchDir dir;
  VtuSeries one(dir.path(), sim.box(), SeriesOptions{.piece = 1, .pieces = 2});
  const auto owned = split(sim.particles().size(), 2);
  one.write_piece(sim, owned[1]);
  one.list_pieces();
  EXPECT_TRUE(fs::exists(dir / "frames/frame_000000_r1.vtu"));
  EXPECT_FALSE(fs::exists(dir / "box.vtu"));
  EXPECT_FALSE(fs::exists(dir / "series.pvd"));
  EXPECT_FALSE(fs::exists(dir / "frames/frame_000000.pvtu"));
  EXPECT_EQ(one.frames_written(), 1u);
}

TEST(VtuPieces, ASeriesOfPiecesResumes) {
  Simulation sim = make_sim();
  ScratchDir dir;
  std::vector<double> times;
  for (int f = 0; f < 3; ++f) {
    times.push_back(sim.time());
    write_pieces(dir.path(), sim, 2, /*resume=*/f > 0);
    ASSERT_TRUE(sim.run(20).ok());
  }
  ASSERT_EQ(mgcd::io::read_pvd(dir / "series.pvd").size(), 3u);
  // A resume at the time of frame 1 keeps frame 0 and writes index 1 again, on 3 ranks now.
  Simulation again = make_sim();
  ASSERT_TRUE(again.run(20).ok());
  ASSERT_EQ(again.time(), times[1]);
  write_pieces(dir.path(), again, 3, /*resume=*/true);
  const auto entries = mgcd::io::read_pvd(dir / "series.pvd");
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].time, times[0]);
  EXPECT_EQ(entries[1].time, times[1]);
  EXPECT_EQ(entries[1].file, "frames/frame_000001.pvtu");
  auto g = read<vtkXMLPUnstructuredGridReader>(dir / entries[1].file);
  EXPECT_EQ(static_cast<std::size_t>(g->GetNumberOfPoints()), again.particles().size());
}

TEST(VtuPieces, MisuseIsAnError) {
  const Simulation sim = make_sim();
  ScratchDir dir;
  VtuSeries pieces(dir / "p", sim.box(), SeriesOptions{.pieces = 2});
  EXPECT_THROW(pieces.write_frame(sim), mgcd::io::Error);
  EXPECT_THROW(pieces.list_pieces(), mgcd::io::Error);
  EXPECT_THROW(pieces.write_piece(sim, std::vector<std::uint8_t>(3, 1)), mgcd::io::Error);
  VtuSeries whole(dir / "w", sim.box());
  EXPECT_THROW(whole.write_piece(sim, std::vector<std::uint8_t>(sim.particles().size(), 1)),
               mgcd::io::Error);
}

}  // namespace

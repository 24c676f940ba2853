#include "vtk_frame.hpp"

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkTypeInt64Array.h>
#include <vtkTypeUInt32Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>
#include <bit>
#include <string>
#include <utility>

#include "mgcd/core/assert.hpp"
#include "mgcd/io/atomic_file.hpp"
#include "mgcd/io/error.hpp"

namespace mgcd::io::detail {
namespace fs = std::filesystem;

namespace {

static_assert(sizeof(dem::Vec3d) == 3 * sizeof(double), "Vec3d arrays are read as packed xyz");

// The arrays borrow the snapshot's buffers (no copy): VTK only reads them while the writer
// runs, and the snapshot outlives the writer. `save = 1` tells VTK not to free them.
template <class Array, int Components = 1, class T>
vtkNew<Array> borrow(const char* name, const T* data, std::size_t tuples) {
  using V = typename Array::ValueType;
  static_assert(sizeof(T) == Components * sizeof(V), "the buffer's element is one tuple");
  vtkNew<Array> a;
  a->SetName(name);
  a->SetNumberOfComponents(Components);
  if (tuples > 0)
    a->SetArray(const_cast<V*>(reinterpret_cast<const V*>(data)),
                static_cast<vtkIdType>(tuples) * Components, /*save=*/1);
  return a;
}

vtkNew<vtkDoubleArray> vec3_array(const char* name, const std::vector<dem::Vec3d>& v) {
  return borrow<vtkDoubleArray, 3>(name, v.data(), v.size());
}

void add_time(vtkUnstructuredGrid* g, double time, std::uint64_t step) {
  vtkNew<vtkDoubleArray> t;
  t->SetName("TimeValue");
  t->SetNumberOfTuples(1);
  t->SetValue(0, time);
  vtkNew<vtkTypeInt64Array> s;
  s->SetName("step");
  s->SetNumberOfTuples(1);
  s->SetValue(0, static_cast<vtkTypeInt64>(step));
  g->GetFieldData()->AddArray(t);
  g->GetFieldData()->AddArray(s);
}

// offsets[c] = c per_cell (c = 0..cells), connectivity[k] = k: cells of consecutive points.
void fill_cells(std::vector<std::int64_t>& offsets, std::vector<std::int64_t>& connectivity,
                std::size_t cells, int per_cell) {
  offsets.resize(cells + 1);
  connectivity.resize(cells * static_cast<std::size_t>(per_cell));
  for (std::size_t c = 0; c <= cells; ++c) offsets[c] = static_cast<std::int64_t>(c * per_cell);
  for (std::size_t k = 0; k < connectivity.size(); ++k)
    connectivity[k] = static_cast<std::int64_t>(k);
}

void set_cells(vtkUnstructuredGrid* g, const std::vector<std::int64_t>& offsets,
               const std::vector<std::int64_t>& connectivity, int cell_type) {
  vtkNew<vtkCellArray> ca;
  ca->SetData(borrow<vtkTypeInt64Array>("offsets", offsets.data(), offsets.size()),
              borrow<vtkTypeInt64Array>("connectivity", connectivity.data(), connectivity.size()));
  g->SetCells(cell_type, ca);
}

// Appended raw binary, LZ4, UInt64 headers: cheap to write and to read (tests/io's
// mgcd_vtk_frame_cost times a frame), and ParaView opens it. The writer writes AtomicFile's
// temporary file itself (VTK 9.1 has no public stream hook, and rendering into its output
// string instead is 5-10x slower), which is then renamed into place like every file of mgcd.
void write_grid(const fs::path& file, vtkUnstructuredGrid* g) {
  AtomicFile out(file, /*overwrite=*/true);
  out.finish();  // closes AtomicFile's own (empty) stream on the temporary file
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetInputData(g);
  w->SetDataModeToAppended();
  w->EncodeAppendedDataOff();
  w->SetCompressorTypeToLZ4();
  w->SetHeaderTypeToUInt64();
  // Blocks of 1 MiB instead of VTK's 32 KiB: half the CPU time and a third of the wall time
  // of a 10^6-particle frame (measured; mgcd_vtk_frame_cost), and as well compressed.
  w->SetBlockSize(std::size_t{1} << 20);
  w->SetFileName(out.temp_path().c_str());
  if (w->Write() != 1 || w->GetErrorCode() != 0)
    throw Error(fmt::format("cannot write '{}': the VTK XML writer failed (vtkErrorCode {}; "
                            "disk full or not writable?)",
                            file.string(), w->GetErrorCode()));
  out.commit();
}

}  // namespace

namespace {

// v restricted to the slots `keep` lists, in place (keep ascending).
template <class T>
void keep_only(std::vector<T>& v, const std::vector<std::uint32_t>& keep) {
  for (std::size_t k = 0; k < keep.size(); ++k) v[k] = v[keep[k]];
  v.resize(keep.size());
}

// A rank's piece: the owned particles, and the contacts with an owned i-end (their other
// ends renumbered into the piece, or into the partner arrays when another rank owns them).
void keep_owned(FrameData& f, std::span<const std::uint8_t> owned) {
  MGCD_ASSERT(owned.size() == f.position.size(), "one owned flag per particle");
  constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  std::vector<std::uint32_t> keep, at(owned.size(), kNone);
  for (std::size_t k = 0; k < owned.size(); ++k)
    if (owned[k] != 0) {
      at[k] = static_cast<std::uint32_t>(keep.size());
      keep.push_back(static_cast<std::uint32_t>(k));
    }
  f.partner_position.clear();
  f.partner_id.clear();
  std::size_t m = 0;
  for (const dem::ContactRecord& r : f.contacts) {
    if (at[r.i] == kNone) continue;
    dem::ContactRecord c = r;
    c.i = at[r.i];
    if (r.j != dem::ContactRecord::kWall) {
      c.j = at[r.j];
      if (c.j == kNone) {
        c.j = static_cast<std::uint32_t>(keep.size() + f.partner_position.size());
        f.partner_position.push_back(f.position[r.j]);
        f.partner_id.push_back(f.id[r.j]);
      }
    }
    f.contacts[m++] = c;
  }
  f.contacts.resize(m);
  keep_only(f.position, keep);
  keep_only(f.velocity, keep);
  keep_only(f.omega, keep);
  keep_only(f.force, keep);
  keep_only(f.radius, keep);
  keep_only(f.id, keep);
  keep_only(f.type, keep);
  keep_only(f.coordination, keep);
  keep_only(f.grid_level, keep);
}

}  // namespace

void snapshot(const dem::Simulation& sim, bool with_contacts, FrameData& f,
              std::span<const std::uint8_t> owned) {
  const dem::ParticleStore& p = sim.particles();
  f.step = sim.step_count();
  f.time = sim.time();
  f.box = sim.box();
  f.position = p.position;
  f.velocity = p.velocity;
  f.omega = p.omega;
  f.force = p.force;
  f.radius = p.radius;
  f.id.resize(p.id.size());
  std::transform(p.id.begin(), p.id.end(), f.id.begin(),
                 [](std::uint64_t v) { return static_cast<std::int64_t>(v); });
  f.type = p.species;
  f.coordination = sim.coordination();
  sim.native_levels(f.grid_level);
  MGCD_ASSERT(f.grid_level.size() == f.position.size(), "one grid level per particle");
  f.with_contacts = with_contacts;
  if (with_contacts)
    f.contacts = sim.contacts();
  else
    f.contacts.clear();
  f.partner_position.clear();
  f.partner_id.clear();
  if (!owned.empty()) keep_owned(f, owned);
  if (f.vertex_offsets.size() != f.position.size() + 1)
    fill_cells(f.vertex_offsets, f.vertex_connectivity, f.position.size(), 1);
}

void write_particles_vtu(const fs::path& file, const FrameData& f) {
  const std::size_t n = f.position.size();
  vtkNew<vtkUnstructuredGrid> g;
  vtkNew<vtkPoints> points;
  points->SetData(vec3_array("Points", f.position));
  g->SetPoints(points);
  set_cells(g, f.vertex_offsets, f.vertex_connectivity, VTK_VERTEX);
  vtkPointData* pd = g->GetPointData();
  pd->AddArray(borrow<vtkTypeInt64Array>("id", f.id.data(), n));
  pd->AddArray(borrow<vtkDoubleArray>("radius", f.radius.data(), n));
  pd->AddArray(borrow<vtkTypeUInt32Array>("type", f.type.data(), n));
  pd->AddArray(vec3_array("velocity", f.velocity));
  pd->AddArray(vec3_array("omega", f.omega));
  pd->AddArray(vec3_array("force", f.force));
  pd->AddArray(borrow<vtkTypeUInt32Array>("coordination", f.coordination.data(), n));
  pd->AddArray(borrow<vtkUnsignedCharArray>("grid_level", f.grid_level.data(), n));
  add_time(g, f.time, f.step);
  write_grid(file, g);
}

void write_contacts_vtu(const fs::path& file, const FrameData& f) {
  const std::size_t m = f.contacts.size();
  std::vector<dem::Vec3d> ends(2 * m);
  std::vector<double> normal_force(m), overlap(m);
  std::vector<std::int64_t> id_i(m), id_j(m);
  const dem::Vec3d period(f.box.lx, f.box.ly, 0.0);
  const std::size_t n = f.position.size();
  for (std::size_t c = 0; c < m; ++c) {
    const dem::ContactRecord& r = f.contacts[c];
    const dem::Vec3d& xi = f.position[r.i];
    ends[2 * c] = xi;
    if (r.j == dem::ContactRecord::kWall) {
      ends[2 * c + 1] = dem::Vec3d(xi.x(), xi.y(), 0.0);
      id_j[c] = -1;
    } else {
      // j's image seen from i: the branch vector is x_i - (x_j + shift L) (mgcd::Pair).
      const dem::Vec3d shift(r.shift[0], r.shift[1], r.shift[2]);
      const bool here = r.j < n;
      ends[2 * c + 1] =
          (here ? f.position[r.j] : f.partner_position[r.j - n]) + shift.cwiseProduct(period);
      id_j[c] = here ? f.id[r.j] : f.partner_id[r.j - n];
    }
    id_i[c] = f.id[r.i];
    normal_force[c] = r.normal_force;
    overlap[c] = r.overlap;
  }
  vtkNew<vtkUnstructuredGrid> g;
  vtkNew<vtkPoints> points;
  points->SetData(vec3_array("Points", ends));
  g->SetPoints(points);
  std::vector<std::int64_t> offsets, connectivity;
  fill_cells(offsets, connectivity, m, 2);
  set_cells(g, offsets, connectivity, VTK_LINE);
  vtkCellData* cd = g->GetCellData();
  cd->AddArray(borrow<vtkDoubleArray>("normal_force", normal_force.data(), m));
  cd->AddArray(borrow<vtkDoubleArray>("overlap", overlap.data(), m));
  cd->AddArray(borrow<vtkTypeInt64Array>("id_i", id_i.data(), m));
  cd->AddArray(borrow<vtkTypeInt64Array>("id_j", id_j.data(), m));
  add_time(g, f.time, f.step);
  write_grid(file, g);
}

namespace {

// An array as a .pvtu declares it: the name, VTK's type name and the components, as the
// piece writers above write it.
struct ArrayDecl {
  const char* name;
  const char* type;
  int components;
};
constexpr ArrayDecl kParticleArrays[] = {
    {"id", "Int64", 1},           {"radius", "Float64", 1},       {"type", "UInt32", 1},
    {"velocity", "Float64", 3},   {"omega", "Float64", 3},        {"force", "Float64", 3},
    {"coordination", "UInt32", 1}, {"grid_level", "UInt8", 1}};
constexpr ArrayDecl kContactArrays[] = {
    {"normal_force", "Float64", 1}, {"overlap", "Float64", 1}, {"id_i", "Int64", 1},
    {"id_j", "Int64", 1}};

void write_pvtu(const fs::path& file, const char* data_tag, std::span<const ArrayDecl> arrays,
                const std::vector<std::string>& sources) {
  std::string text = fmt::format(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" "
      "byte_order=\"{}\" header_type=\"UInt64\">\n  <PUnstructuredGrid GhostLevel=\"0\">\n"
      "    <{}>\n",
      std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian", data_tag);
  for (const ArrayDecl& a : arrays)
    text += fmt::format(
        "      <PDataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"/>\n", a.type,
        a.name, a.components);
  text += fmt::format(
      "    </{}>\n    <PPoints>\n      <PDataArray type=\"Float64\" Name=\"Points\" "
      "NumberOfComponents=\"3\"/>\n    </PPoints>\n",
      data_tag);
  for (const std::string& s : sources) text += fmt::format("    <Piece Source=\"{}\"/>\n", s);
  text += "  </PUnstructuredGrid>\n</VTKFile>\n";
  AtomicFile out(file, /*overwrite=*/true);
  out.write(text);
  out.commit();
}

}  // namespace

void write_particles_pvtu(const fs::path& file, const std::vector<std::string>& sources) {
  write_pvtu(file, "PPointData", kParticleArrays, sources);
}

void write_contacts_pvtu(const fs::path& file, const std::vector<std::string>& sources) {
  write_pvtu(file, "PCellData", kContactArrays, sources);
}

void write_box_vtu(const fs::path& file, const dem::PackingBox& box) {
  const double x = box.lx, y = box.ly, z = box.height;
  // VTK_HEXAHEDRON order: the bottom face counter-clockwise seen from above, then the top face.
  const std::vector<dem::Vec3d> corners{{0, 0, 0}, {x, 0, 0}, {x, y, 0}, {0, y, 0},
                                        {0, 0, z}, {x, 0, z}, {x, y, z}, {0, y, z}};
  vtkNew<vtkUnstructuredGrid> g;
  vtkNew<vtkPoints> points;
  points->SetData(vec3_array("Points", corners));
  g->SetPoints(points);
  std::vector<std::int64_t> offsets, connectivity;
  fill_cells(offsets, connectivity, 1, 8);
  set_cells(g, offsets, connectivity, VTK_HEXAHEDRON);
  const std::pair<const char*, double> sizes[] = {{"lx", x}, {"ly", y}, {"height", z}};
  for (const auto& [name, value] : sizes) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfTuples(1);
    a->SetValue(0, value);
    g->GetFieldData()->AddArray(a);
  }
  write_grid(file, g);
}

}  // namespace mgcd::io::detail

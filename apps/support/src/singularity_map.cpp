// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/singularity_map.hpp"
#include "asmc/common/npy.hpp"
#include "asmc/common/shortest.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <fstream>
#include <limits>
#include <thread>

#include "asmc/common/errors.hpp"

namespace sg = asmc::singularity;
using nlohmann::json;

namespace asmc::app {
namespace {

/// asmc/common/shortest.hpp: ~10 % fewer bytes of map.csv than %.17g.
void append_number(std::string& s, double v) {
  append_shortest(s, v);
}

/// log10 sigma_min as float32 bytes in hex (the figure's pixels travel as JSON text).
void append_pixel(std::string& hex, double sigma_min) {
  const float f = static_cast<float>(std::log10(std::max(sigma_min, 1e-16)));
  unsigned char b[sizeof f];
  std::memcpy(b, &f, sizeof f);
  static const char* digits = "0123456789abcdef";
  char text[2 * sizeof f];
  for (std::size_t k = 0; k < sizeof f; ++k) {
    text[2 * k] = digits[b[k] >> 4];
    text[2 * k + 1] = digits[b[k] & 15];
  }
  hex.append(text, sizeof text);
}

/// The columns of map.csv and map.npy: u, v, det, sigma_min, condition, rank, rate_map_det.
constexpr std::size_t kMapColumns = 7;

/// One map.csv line: the shortest round-trip text of each column (rank: an integer).
void append_csv_line(std::string& csv, const std::array<double, kMapColumns>& row) {
  char line[kMapColumns * 32];  // 32 bytes a column: more than any double's text needs
  std::size_t n = 0;
  for (std::size_t c = 0; c < kMapColumns; ++c) {
    char* const last = line + sizeof line - 1;  // room for the separator
    const auto r = c == 5 ? std::to_chars(line + n, last, static_cast<int>(row[c]))
                          : std::to_chars(line + n, last, row[c]);
    n = static_cast<std::size_t>(r.ptr - line);
    line[n++] = c + 1 < kMapColumns ? ',' : '\n';
  }
  csv.append(line, n);
}

/// One map.npy row as little-endian float64 bytes: the doubles map.csv's text reads back as
/// (every finite or infinite value itself; a NaN as the "nan" or "-nan" of its sign reads).
void append_npy_row(json::binary_t& bytes, const std::array<double, kMapColumns>& row) {
  std::array<std::uint8_t, kMapColumns * sizeof(double)> out;
  for (std::size_t c = 0; c < kMapColumns; ++c) {
    double v = row[c];
    if (std::isnan(v)) v = std::copysign(std::numeric_limits<double>::quiet_NaN(), v);
    const auto bits = std::bit_cast<std::uint64_t>(v);
    for (std::size_t k = 0; k < sizeof(double); ++k)
      out[c * sizeof(double) + k] = static_cast<std::uint8_t>(bits >> (8 * k));
  }
  bytes.insert(bytes.end(), out.begin(), out.end());
}

int hex_value(char c) {
  return c <= '9' ? c - '0' : c - 'a' + 10;
}

char sign_char(double v) {
  return v < 0 ? 'n' : (v == 0 ? 'z' : 'p');
}

/// The figure's pixels (float32 log10 sigma_min, u fastest: gnuplot `binary array`), pooled
/// over stride x stride grid points by their least value, so a thin near-singular band shows
/// at any grid size; the stride keeps the image within kFigurePixels per axis (the PNG has
/// fewer pixels than that, so a finer image only slows gnuplot down).
void write_figure_pixels(OutputDir& out, const std::string& prefix, const sg::MapSpec& s,
                         const std::vector<json>& blocks, MapTables& t) {
  const int nu = s.points[0], nv = s.points[1];
  t.image_stride = std::max(1, (std::max(nu, nv) + kFigurePixels - 1) / kFigurePixels);
  const int k = t.image_stride;
  t.image_points = {(nu + k - 1) / k, (nv + k - 1) / k};
  std::vector<float> pooled(
      static_cast<std::size_t>(t.image_points[0]) * static_cast<std::size_t>(t.image_points[1]),
      INFINITY);
  std::size_t grid = 0;  // grid index j nu + i of the next pixel, over the blocks in order
  for (const auto& b : blocks) {
    const std::string& hex = b["image"].get_ref<const std::string&>();
    for (std::size_t p = 0; p + 8 <= hex.size(); p += 8, ++grid) {
      unsigned char bytes[4];
      for (std::size_t c = 0; c < 4; ++c)
        bytes[c] = static_cast<unsigned char>(16 * hex_value(hex[p + 2 * c]) +
                                              hex_value(hex[p + 2 * c + 1]));
      float value;
      std::memcpy(&value, bytes, sizeof value);
      const std::size_t i = grid % static_cast<std::size_t>(nu),
                        j = grid / static_cast<std::size_t>(nu);
      float& cell =
          pooled[(j / static_cast<std::size_t>(k)) * static_cast<std::size_t>(t.image_points[0]) +
                 i / static_cast<std::size_t>(k)];
      cell = std::min(cell, value);
    }
  }
  t.image = out.staging() / (prefix + ".map-image.bin");
  std::ofstream f(t.image, std::ios::binary);
  f.write(reinterpret_cast<const char*>(pooled.data()),
          static_cast<std::streamsize>(pooled.size() * sizeof(float)));
}

/// The loci and the figure's pixel file of a complete map, then the figure.
void write_loci_and_figure(OutputDir& out, const std::string& prefix, const sg::MapSpec& s,
                           const std::string& header, const std::vector<json>& blocks, MapTables& t,
                           const std::function<void(const MapTables&)>& figure) {
  // the loci from the sign strings of the blocks, joined in grid order (u fastest)
  const int nu = s.points[0], nv = s.points[1];
  std::string det, rate;
  det.reserve(static_cast<std::size_t>(nu) * static_cast<std::size_t>(nv));
  rate.reserve(det.capacity());
  for (const auto& b : blocks) {
    det += b["det"].get_ref<const std::string&>();
    rate += b["rate"].get_ref<const std::string&>();
  }
  std::vector<double> u(static_cast<std::size_t>(nu)), v(static_cast<std::size_t>(nv));
  for (int i = 0; i < nu; ++i) u[static_cast<std::size_t>(i)] = sg::map_coordinate(s, 0, i);
  for (int j = 0; j < nv; ++j) v[static_cast<std::size_t>(j)] = sg::map_coordinate(s, 1, j);
  auto write_cells = [&](const std::string& file, const std::string& signs) {
    // singularity's locus rule on the signs alone (no 56-byte MapPoint per pose)
    std::ofstream f(out.file(prefix + file));
    f << header << "\n";
    std::size_t cells = 0;
    std::string line;
    sg::for_each_sign_change_cell(
        nu, nv, [&](std::size_t k) { return signs[k] == 'n'; },
        [&](std::size_t k) { return signs[k] == 'z'; },
        [&](int i, int j) {
          const auto iu = static_cast<std::size_t>(i), jv = static_cast<std::size_t>(j);
          line.clear();
          append_number(line, 0.5 * (u[iu] + u[iu + 1]));
          line += ',';
          append_number(line, 0.5 * (v[jv] + v[jv + 1]));
          f << line << '\n';
          ++cells;
        });
    return cells;
  };
  write_figure_pixels(out, prefix, s, blocks, t);
  t.locus_cells = write_cells("locus.csv", det);
  t.coordinate_cells = write_cells("coordinate_locus.csv", rate);
  if (figure) figure(t);
}

/// A job on its own thread from construction; finish() joins it and rethrows what it threw.
/// The destructor joins too (an exception elsewhere), dropping the job's error.
class Background {
 public:
  explicit Background(std::function<void()> job)
      : thread_([this, job = std::move(job)] {
          try {
            job();
          } catch (...) {
            error_ = std::current_exception();
          }
        }) {}
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;
  ~Background() {
    if (thread_.joinable()) thread_.join();
  }
  void finish() {
    thread_.join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::exception_ptr error_;  // before thread_: set by the job
  std::thread thread_;
};

/// The numbers of a block's map.csv lines (shortest round-trip text: the same doubles).
void parse_map_csv(const std::string& csv, std::vector<double>& values) {
  values.clear();
  const char* p = csv.data();
  const char* const end = p + csv.size();
  while (p != end) {
    double v = 0;
    const auto r = std::from_chars(p, end, v);
    if (r.ec != std::errc() || r.ptr == end || (*r.ptr != ',' && *r.ptr != '\n'))
      throw NumericalFailure("map block: unreadable CSV number at byte " +
                             std::to_string(p - csv.data()));
    values.push_back(v);
    p = r.ptr + 1;
  }
}

/// map.npy: the finished blocks' rows (u, v, det, sigma_min, condition, rank, rate_map_det) as
/// a (poses, 7) float64 array, the same doubles as map.csv: a block's "npy" bytes, or (a block
/// of a checkpoint, which carries none) the numbers read back from its CSV text.
void write_map_npy(const std::filesystem::path& file, const std::vector<json>& blocks,
                   std::size_t poses) {
  std::ofstream f(file, std::ios::binary);
  f << npy_header(poses, kMapColumns);
  std::vector<double> values;
  std::size_t written = 0;
  for (const auto& b : blocks) {
    if (b.is_null()) continue;
    const auto npy = b.find("npy");
    if (npy != b.end() && npy->is_binary()) {
      const auto& bytes = npy->get_binary();
      f.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
      written += bytes.size() / sizeof(double);
      continue;
    }
    parse_map_csv(b["csv"].get_ref<const std::string&>(), values);
    write_npy_values(f, values);
    written += values.size();
  }
  f.close();
  if (written != poses * kMapColumns)
    throw NumericalFailure("map.npy: " + std::to_string(written) + " numbers for " +
                           std::to_string(poses) + " poses");
  if (!f) throw NumericalFailure("cannot write " + file.string());
}

}  // namespace

json map_block(const Hexapod& h, double length, const sg::MapSpec& s, std::size_t b) {
  const auto [begin, end] = sg::map_block_range(s, b);
  sg::FastWorkspace kernel;
  const auto points = sg::compute_map_rows(h, length, s, begin, end, &kernel);
  std::string csv, det, rate, image;
  csv.reserve(points.size() * 112);
  image.reserve(points.size() * 8);
  json::binary_t values;
  values.reserve(points.size() * kMapColumns * sizeof(double));
  double lo = INFINITY, hi = 0;
  for (const auto& p : points) {
    const std::array<double, kMapColumns> row{
        p.u, p.v, p.det, p.sigma_min, p.condition, static_cast<double>(p.rank), p.rate_map_det};
    append_csv_line(csv, row);
    append_npy_row(values, row);
    append_pixel(image, p.sigma_min);
    det += sign_char(p.det);
    rate += sign_char(p.rate_map_det);
    lo = std::min(lo, p.sigma_min);
    hi = std::max(hi, p.sigma_min);
  }
  json j;  // moved in: an initializer list would copy the ~100 KB strings
  j["csv"] = std::move(csv);
  j["npy"] = std::move(values);
  j["det"] = std::move(det);
  j["rate"] = std::move(rate);
  j["image"] = std::move(image);
  j["sigma_min"] = {lo, hi};
  j["kernel"] = {kernel.qr_solves, kernel.fallbacks};
  return j;
}

void drop_map_npy_rows(std::vector<json>& blocks) {
  for (auto& b : blocks)
    if (b.is_object()) b.erase("npy");
}

MapTables write_map_tables(OutputDir& out, const sg::MapSpec& s,
                           const std::array<std::string, 2>& names, const std::vector<json>& blocks,
                           bool complete, const std::function<void(const MapTables&)>& figure,
                           const std::string& prefix) {
  MapTables t;
  t.sigma_min_lo = INFINITY;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (blocks[b].is_null()) continue;
    const auto [begin, end] = sg::map_block_range(s, b);
    t.rows_done += static_cast<std::size_t>(end - begin);
    t.sigma_min_lo = std::min(t.sigma_min_lo, blocks[b]["sigma_min"][0].get<double>());
    t.sigma_min_hi = std::max(t.sigma_min_hi, blocks[b]["sigma_min"][1].get<double>());
    // blocks of a checkpoint written before the counters existed carry none
    const json kernel = blocks[b].value("kernel", json::array({0, 0}));
    t.qr_solves += kernel[0].get<std::size_t>();
    t.svd_fallbacks += kernel[1].get<std::size_t>();
  }
  const std::string header = names[0] + "," + names[1];
  // map.csv and map.npy on their own threads (only this thread touches `out`): the loci, the
  // pixels and the figure meanwhile; joined before returning, also on an exception
  const std::size_t poses = t.rows_done * static_cast<std::size_t>(s.points[0]);
  Background csv([&, file = out.file(prefix + "map.csv")] {
    std::ofstream f(file);
    f << header << ",det,sigma_min,condition,rank,rate_map_det\n";
    for (const auto& b : blocks)
      if (!b.is_null()) f << b["csv"].get_ref<const std::string&>();
    f.close();
    if (!f) throw NumericalFailure("cannot write " + file.string());
  });
  Background npy([&, file = out.file(prefix + "map.npy")] { write_map_npy(file, blocks, poses); });
  if (complete) write_loci_and_figure(out, prefix, s, header, blocks, t, figure);
  csv.finish();
  npy.finish();
  return t;
}

}  // namespace asmc::app

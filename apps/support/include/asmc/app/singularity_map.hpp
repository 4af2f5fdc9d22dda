// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// `asmc singularity map` over threads and MPI ranks, interruptible (docs/singularity.md,
/// "Threads, MPI and --resume"). The grid is cut into blocks of whole rows (a layout that
/// depends on the grid only); a block is computed and formatted as CSV by one worker, so the
/// gathered result, the checkpoint and the files are the same for any thread or rank count.
#include <array>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "asmc/app/output_dir.hpp"
#include "asmc/app/toml_reader.hpp"
#include "asmc/model/hexapod.hpp"
#include "asmc/singularity/map.hpp"

namespace asmc::app {

/// The block layout (rows per block, blocks) of singularity/map.hpp.
using singularity::map_block_rows;
using singularity::map_blocks;

/// Block `b`: its map.csv lines ("csv"), its map.npy rows ("npy": binary, little-endian
/// float64, the doubles the CSV text reads back as), the signs of det W and det E per pose
/// ("n" < 0, "z" = 0, "p" > 0), the figure's pixels (hex float32) and the range of sigma_min,
/// as JSON (the unit run_distributed gathers; CBOR carries the bytes between ranks as they are).
nlohmann::json map_block(const Hexapod& h, double length, const singularity::MapSpec& spec,
                         std::size_t b);

/// Removes the blocks' "npy" bytes (before a checkpoint: JSON text would spell every byte
/// out; write_map_tables reads a block without them back from its CSV text, the same doubles).
void drop_map_npy_rows(std::vector<nlohmann::json>& blocks);

/// The most pixels per axis of the map figure's image (docs/singularity.md, map.png).
inline constexpr int kFigurePixels = 600;

struct MapTables {
  std::size_t rows_done = 0, locus_cells = 0, coordinate_cells = 0;
  /// Poses whose extreme eigenvalues Eigen's QR gave (not certified) and poses handed to
  /// JacobiSVD (ill-conditioned) by the fast kernel (docs/singularity.md).
  std::size_t qr_solves = 0, svd_fallbacks = 0;
  double sigma_min_lo = 0, sigma_min_hi = 0;
  /// Complete maps: float32 log10 sigma_min (u fastest) in the staging folder, for the
  /// figure (gnuplot reads it as a binary array, far faster than map.csv); not an output.
  /// Each pixel is the least over image_stride x image_stride grid points (at most
  /// kFigurePixels per axis); image_points: the pixels per axis.
  std::filesystem::path image;
  int image_stride = 1;
  std::array<int, 2> image_points{0, 0};
};

/// Writes <prefix>map.csv (the finished blocks, in grid order), <prefix>map.npy (the same rows
/// and columns as a (poses, 7) float64 array in NumPy's .npy format: the blocks' "npy" bytes,
/// or the doubles read back from the CSV text of a block without them) and, for a complete map,
/// locus.csv (det W changes sign) and coordinate_locus.csv (det E changes sign). `names`: the axes.
/// `figure` (complete maps; may be empty) is called with the tables once the loci and the pixel
/// file are written, while map.csv (the bulk: ~100 bytes a pose) and map.npy are still being
/// written by two other threads: the figure (gnuplot) and the two tables overlap.
MapTables write_map_tables(OutputDir& out, const singularity::MapSpec& spec,
                           const std::array<std::string, 2>& names,
                           const std::vector<nlohmann::json>& blocks, bool complete,
                           const std::function<void(const MapTables&)>& figure = {},
                           const std::string& prefix = "");

/// The hexapod coordinates q = (X, Y, Z, phi1, phi2, phi3), as map axes are named.
using singularity::hexapod_coordinates;

/// A [singularity.map] table (docs/singularity.md: axes, pose, u_range, v_range, points,
/// threads) for a hexapod whose home pose is `home`; `length`: L [m]. InputError naming the
/// file and key on bad input (the spec is validated by the caller: validate_map).
singularity::MapSpec read_map_spec(const TomlSection& map_table, const VecN<double>& home,
                                   double length);

/// Every block of the map computed in this process, in order (map_block on each).
std::vector<nlohmann::json> compute_map_blocks(const Hexapod& h, const singularity::MapSpec& spec);

/// <prefix>map.png: log10 sigma_min with the mechanism locus (det W = 0, black) and the
/// orientation-coordinate locus (det E = 0, white) on top; `t` of a complete map. Removes the
/// pixel file t.image afterwards.
void draw_map_figure(OutputDir& out, const std::string& prefix, HexapodOrientation orientation,
                     const singularity::MapSpec& spec, const MapTables& t);

}  // namespace asmc::app

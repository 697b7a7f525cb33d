// An offset shell of the model: the outer boundary of the voxels that come within a distance of
// the model, every cavity filled. It is closed, 2-manifold, outward and at least that distance
// from the model everywhere, whatever the model is (open, self-intersecting, several components),
// so it is a valid cage to start from: a tight, dense net that decimation and contraction coarsen
// and settle (see pipeline.h, NetSource::Shell).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "core/bvh.h"
#include "core/mesh.h"

namespace autocage {

/// The voxel edge an unset ShellOptions::cell means, and the finest one, relative to the
/// diagonal.
constexpr double kShellCell = 1.0 / 40;
constexpr double kFinestShellCell = 1e-3;
/// The most cells a shell's grid may have.
constexpr long long kMaxShellCells = 16LL << 20;

struct ShellOptions {
  // Voxel edge, relative to the model's bbox diagonal (unset: kShellCell; in the pipeline, chosen
  // by the budget).
  std::optional<double> cell = std::nullopt;
  double offset = 0.00375;  // least distance from the model, relative to the diagonal
  // At most this many pieces plus handles (unset or 0: as many as the model makes): gaps between
  // pieces and holes through them are bridged, the narrowest first, by closing the solid with a
  // cube of 2k+1 cells, k = 1, 2, 4, ... up to kMaxShellClosing. A cage of N faces cannot give
  // each of many pieces or handles a fair share. Unset in the pipeline: chosen by the budget.
  std::optional<int> max_components = std::nullopt;
};

constexpr int kMaxShellClosing = 8;  // cells

struct ShellStats {
  double cell = 0;             // the voxel edge, relative to the diagonal
  int nx = 0, ny = 0, nz = 0;  // grid size in cells
  int solid_cells = 0;         // cells inside the shell
  int filled_cells = 0;        // of which added to make the boundary manifold
  int components = 0;          // separate pieces of the shell
  int genus = 0;               // its handles, over all pieces
  int closing = 0;             // k of the closing that bridged gaps (0: none)
};

/// The grid cells a shell was made of, for showing how: cell (i, j, k) is the cube from
/// origin + size * (i, j, k) to origin + size * (i + 1, j + 1, k + 1).
struct ShellCells {
  Vec3 origin = Vec3::Zero();
  double size = 0;
  std::vector<std::array<int, 3>> near;    // marked: within reach of the model
  std::vector<std::array<int, 3>> filled;  // made solid besides: the inside, cavities, bridged
                                           // gaps, and the cells that keep the boundary manifold
};

/// The shell around the model of `bvh` (whose bbox diagonal is `diagonal`), and its cells if
/// asked. Raises OptionError for options out of range or a grid of more than kMaxShellCells.
Mesh offset_shell(const TriangleBvh& bvh, double diagonal, const ShellOptions& options,
                  ShellStats* stats = nullptr, ShellCells* cells = nullptr);
/// The cells of the grid offset_shell() would make with these options.
long long shell_grid_cells(const TriangleBvh& bvh, double diagonal, const ShellOptions& options);

}  // namespace autocage

// The learned image-to-board mapping of Zhu et al. (binocular-navigation paper, eq. 13-15), kept
// as a comparison model beside the pinhole calibration: a 2-5-2 back-propagation network maps
// pixel coordinates of one board view to board-plane coordinates; its 27 weights and thresholds
// (eq. 13) are first searched by a genetic algorithm (fitness 1/SSE, eq. 14; roulette selection,
// arithmetic crossover, eq. 15; non-uniform mutation) and then trained by back-propagation.
// The held-out error in mm is reported next to the pinhole model's on the same corners.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/board/chessboard.h"
#include "core/calib/mono.h"
#include "core/camera/camera_model.h"
#include "core/util/progress.h"

namespace furrow::calib {

struct GaBpOptions {
  int hidden_nodes = 5;          // 2-5-2 network (paper)
  int population = 40;           // GA individuals
  int generations = 100;         // GA generations before back-propagation
  double crossover_rate = 0.8;   // chance a selected pair is crossed (arithmetic crossover, eq. 15)
  double mutation_rate = 0.05;   // chance per gene (paper)
  double mutation_decay_b = 2.0; // non-uniform mutation: steps shrink as (1 - t/T)^b
  double weight_bound = 3.0;     // genes live in [-bound, bound]
  double learning_rate = 0.01;   // back-propagation step (paper)
  int bp_iterations = 500;       // back-propagation epochs (paper: 500 iterations)
  double held_out_fraction = 0.3;  // corners kept out of training, scored in mm
  std::uint64_t seed = 1;        // everything is deterministic from this
};

struct GaBpResult {
  std::vector<double> bp_sse_mm2;       // BP only (random start): training SSE (mm^2) after each epoch
  std::vector<double> gabp_sse_mm2;     // BP started from the GA's best individual, same measure
  std::vector<double> ga_best_sse_mm2;  // best training SSE of each GA generation
  double bp_heldout_mm = 0;             // mean board-plane error of the held-out corners
  double gabp_heldout_mm = 0;
  double pinhole_heldout_mm = 0;        // back-projection through the calibrated model (pose from training corners)
  double bp_heldout_max_mm = 0, gabp_heldout_max_mm = 0, pinhole_heldout_max_mm = 0;
  int train_points = 0, test_points = 0;
  std::vector<double> gabp_genes;       // the trained 27 numbers: W1 (5x2), b1 (5), W2 (2x5), b2 (2)
  double ms = 0;
  std::string summary;                  // one line with the three held-out errors
};

// Compares the learned mapping with the pinhole model on one board view. Throws furrow::Error
// when the view has too few corners to hold some out.
GaBpResult compare_learned_mapping(const board::Chessboard& board, const View& view, const camera::Intrinsics& intrinsics,
                                   const GaBpOptions& options = {}, const Progress& progress = {});

}  // namespace furrow::calib

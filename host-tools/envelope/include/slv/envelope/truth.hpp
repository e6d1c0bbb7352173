#pragma once
// What the simulator's truth says a frame should give: where the pipe lies on each laser's stripe,
// and so whether the four features of eq. 5 are expected, cannot be seen, or lie at the border.
#include <array>
#include <span>
#include <vector>

#include "slv/evaluation/stripe_score.hpp"
#include "slv/sim/render/fan_tracer.hpp"
#include "slv/sim/scene/scene.hpp"

namespace slv::envelope {

// One ground-truth stripe centre (the renderer's GroundTruthPoint, reduced to what is scored).
struct TruthPoint {
    int laser = 1;  // 1 or 2
    double u = 0.0;  // an integer column (to 1e-9)
    double v = 0.0;
    bool on_pipe = false;  // on a surface of the pipeline object
};

enum class TruthClass {
    Expected,    // on both lasers the pipe is a run whose ends are both well inside the image
    Edge,        // the pipe crosses both stripes, a run's end within the margin of the border
                 // (a column near the left or right side, or a row near the top or bottom: the
                 // stripe on the pipe leaves the image there)
    NotVisible,  // at least one laser has no point on the pipe
};

[[nodiscard]] const char* describe(TruthClass truth_class);

// Pipe columns closer than this (a gap of at most this many columns) are one run.
inline constexpr int kPipeRunGap = 8;
// A run's ends must be at least this many pixels inside the image (columns from the left and right
// borders, rows from the top and bottom) for the frame to be expected.
inline constexpr int kEdgeMarginColumns = 16;

struct LaserTruth {
    int pipe_columns = 0;  // columns with a truth point on the pipe
    int pipe_runs = 0;     // runs of them (more than one: e.g. two legs of a bend)
    // The widest run's end columns and their truth rows (eq. 5's true boundary points); -1: none.
    int first_column = -1;
    int last_column = -1;
    double first_row = 0.0;
    double last_row = 0.0;
    [[nodiscard]] bool sees_pipe() const { return pipe_columns > 0; }
};

struct TruthSummary {
    TruthClass truth_class = TruthClass::NotVisible;
    std::array<LaserTruth, 2> lasers;
};

struct FrameTruth {
    TruthSummary summary;
    std::array<evaluation::ColumnTruth, 2> rows;  // every truth row per column, all surfaces
};

[[nodiscard]] FrameTruth frame_truth(std::span<const TruthPoint> points, int width, int height,
                                     int edge_margin = kEdgeMarginColumns);

// The renderer's truth: a point is on the pipe if its primitive belongs to the object `pipe_object`.
[[nodiscard]] std::vector<TruthPoint> truth_points(std::span<const sim::render::GroundTruthPoint> points,
                                                   const sim::scene::Scene& scene, const std::string& pipe_object = "pipe0");

}  // namespace slv::envelope

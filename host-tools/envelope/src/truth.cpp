#include "slv/envelope/truth.hpp"

#include <cmath>
#include <string>

namespace slv::envelope {

const char* describe(TruthClass truth_class) {
    switch (truth_class) {
        case TruthClass::Expected: return "expected";
        case TruthClass::Edge: return "edge";
        case TruthClass::NotVisible: return "not visible";
    }
    return "unknown";
}

namespace {

// The pipe runs of one laser from its per-column pipe rows (NaN: no pipe point in the column).
LaserTruth laser_truth(const std::vector<double>& pipe_row) {
    LaserTruth t;
    int run_first = -1;
    int run_last = -1;
    const auto close_run = [&] {
        if (run_first < 0) return;
        ++t.pipe_runs;
        if (t.first_column < 0 || run_last - run_first > t.last_column - t.first_column) {
            t.first_column = run_first;
            t.last_column = run_last;
        }
    };
    for (int u = 0; u < static_cast<int>(pipe_row.size()); ++u) {
        if (std::isnan(pipe_row[static_cast<std::size_t>(u)])) continue;
        ++t.pipe_columns;
        if (run_first >= 0 && u - run_last > kPipeRunGap + 1) {
            close_run();
            run_first = -1;
        }
        if (run_first < 0) run_first = u;
        run_last = u;
    }
    close_run();
    if (t.first_column >= 0) {
        t.first_row = pipe_row[static_cast<std::size_t>(t.first_column)];
        t.last_row = pipe_row[static_cast<std::size_t>(t.last_column)];
    }
    return t;
}

}  // namespace

FrameTruth frame_truth(std::span<const TruthPoint> points, int width, int height, int edge_margin) {
    FrameTruth truth;
    std::array<std::vector<double>, 2> pipe_row;
    for (std::size_t l = 0; l < 2; ++l) {
        truth.rows[l].assign(static_cast<std::size_t>(width), {});
        pipe_row[l].assign(static_cast<std::size_t>(width), NAN);
    }
    for (const TruthPoint& p : points) {
        const long u = std::lround(p.u);
        if (p.laser < 1 || p.laser > 2 || u < 0 || u >= width) continue;
        const auto l = static_cast<std::size_t>(p.laser - 1);
        truth.rows[l][static_cast<std::size_t>(u)].push_back(p.v);
        // Where a column holds two pipe points (the pipe crossing the stripe twice), the first wins.
        if (p.on_pipe && std::isnan(pipe_row[l][static_cast<std::size_t>(u)])) pipe_row[l][static_cast<std::size_t>(u)] = p.v;
    }
    bool both = true;
    bool inside = true;
    for (std::size_t l = 0; l < 2; ++l) {
        LaserTruth& t = truth.summary.lasers[l];
        t = laser_truth(pipe_row[l]);
        both = both && t.sees_pipe();
        const auto row_inside = [&](double v) { return v >= edge_margin && v <= height - 1 - edge_margin; };
        inside = inside && t.sees_pipe() && t.first_column >= edge_margin && t.last_column <= width - 1 - edge_margin &&
                 row_inside(t.first_row) && row_inside(t.last_row);
    }
    truth.summary.truth_class = !both ? TruthClass::NotVisible : inside ? TruthClass::Expected : TruthClass::Edge;
    return truth;
}

std::vector<TruthPoint> truth_points(std::span<const sim::render::GroundTruthPoint> points, const sim::scene::Scene& scene,
                                     const std::string& pipe_object) {
    std::vector<bool> on_pipe(scene.primitives.size());
    for (std::size_t i = 0; i < scene.primitives.size(); ++i) on_pipe[i] = scene.primitives[i]->label.object == pipe_object;
    std::vector<TruthPoint> out;
    out.reserve(points.size());
    for (const auto& g : points) {
        const bool pipe = g.primitive >= 0 && static_cast<std::size_t>(g.primitive) < on_pipe.size() &&
                          on_pipe[static_cast<std::size_t>(g.primitive)];
        out.push_back({g.laser, g.u, g.v, pipe});
    }
    return out;
}

}  // namespace slv::envelope

#include "slv/envelope/runner.hpp"

#include <atomic>
#include <chrono>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "slv/envelope/dvl_hint.hpp"
#include "slv/envelope/truth.hpp"
#include "slv/extraction/sensor_extractor.hpp"
#include "slv/sim/scene/scene_builder.hpp"

namespace slv::envelope {
namespace {

// What one worker keeps per mounting between its cases.
struct MountingWorker {
    calibration::SensorCalibration calibration;
    std::unique_ptr<sim::render::FrameRenderer> renderer;
    LateralPosition lateral;
    sim::render::RenderedFrame frame;

    explicit MountingWorker(Mounting mounting)
        : calibration(mounting_calibration(mounting)), lateral(calibration.geometry, calibration.T_vehicle_camera) {}

    sim::render::FrameRenderer& renderer_for(const sim::render::RenderParameters& parameters) {
        // The cases of one mounting differ only in the marine snow (case_render_parameters).
        if (!renderer || renderer->parameters().image.marine_snow_count != parameters.image.marine_snow_count) {
            renderer = std::make_unique<sim::render::FrameRenderer>(calibration.geometry, parameters);
        }
        return *renderer;
    }
};

// A fresh extractor for every image: no state (a previous frame's seabed, a hint) may pass from
// one unrelated case to the next, or from a frame's clean image to its noisy one.
ImageScore extract_and_score(const calibration::SensorCalibration& calibration, const io::GrayImage& image,
                             const FrameTruth& truth, const LateralPosition& lateral, double hint_mm) {
    extraction::SensorExtractor extractor(calibration);
    if (hint_mm > 0.0) extractor.set_altitude_hint(hint_mm);
    return score_image(extractor.extract(image.view()), truth, &lateral);
}

FrameRecord run_case(const Sweep& sweep, std::size_t index, MountingWorker& worker, bool dvl_hint) {
    const Case& c = sweep.cases[index];
    const sim::scene::Scene scene = sim::scene::scene_from_json(c.scene);
    worker.renderer_for(c.render).render(scene, c.T_world_cam, c.parameters.seed, worker.frame);
    const std::vector<TruthPoint> points = truth_points(worker.frame.ground_truth, scene);
    const auto& camera = worker.calibration.geometry.camera;
    const FrameTruth truth = frame_truth(points, camera.width, camera.height);
    FrameRecord record;
    record.sweep = sweep.name;
    record.mounting = sweep.mounting;
    record.index = static_cast<int>(index);
    record.parameters = c.parameters;
    record.truth = truth.summary;
    double hint_mm = 0.0;
    if (dvl_hint) {
        const auto& n = c.scene.at("seabed").at("normal");
        hint_mm = simulated_dvl_hint_mm(c.T_world_cam, Eigen::Vector3d(n.at(0), n.at(1), n.at(2)), c.parameters.seed);
    }
    record.dvl_hint_mm = hint_mm;
    record.clean = extract_and_score(worker.calibration, worker.frame.clean, truth, worker.lateral, hint_mm);
    record.noisy = extract_and_score(worker.calibration, worker.frame.image, truth, worker.lateral, hint_mm);
    record.saturated_pixels = worker.frame.saturated_pixels;
    return record;
}

}  // namespace

std::vector<FrameRecord> run_sweeps(const std::vector<Sweep>& sweeps, const RunOptions& options) {
    struct Job {
        std::size_t sweep;
        std::size_t index;
    };
    std::vector<Job> jobs;
    for (std::size_t s = 0; s < sweeps.size(); ++s)
        for (std::size_t i = 0; i < sweeps[s].cases.size(); ++i) jobs.push_back({s, i});
    std::vector<FrameRecord> records(jobs.size());
    std::atomic<std::size_t> next{0};
    std::atomic<std::size_t> done{0};
    std::atomic<bool> failed{false};
    std::exception_ptr error;
    std::mutex error_mutex;
    const auto work = [&] {
        std::map<Mounting, std::unique_ptr<MountingWorker>> workers;
        try {
            for (std::size_t j = next++; j < jobs.size() && !failed; j = next++) {
                const Sweep& sweep = sweeps[jobs[j].sweep];
                auto& worker = workers[sweep.mounting];
                if (!worker) worker = std::make_unique<MountingWorker>(sweep.mounting);
                records[j] = run_case(sweep, jobs[j].index, *worker, options.dvl_hint);
                ++done;
            }
        } catch (...) {
            const std::lock_guard<std::mutex> lock(error_mutex);
            if (!error) error = std::current_exception();
            failed = true;
        }
    };
    const int threads = std::max(1, options.threads);
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(work);
    while (done < jobs.size() && !failed) {
        if (options.progress) options.progress(done, jobs.size());
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);
    if (options.progress) options.progress(done, jobs.size());
    return records;
}

}  // namespace slv::envelope

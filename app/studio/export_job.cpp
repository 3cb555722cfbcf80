#include "app/studio/export_job.h"

#include "core/formats/pc2.h"
#include "core/pipeline/evaluation.h"
#include "core/pipeline/retarget_outputs.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace blendmap::studio {

void writeOutputs(const core::Retargeter& r, const core::TakeSolution& solution,
                  const std::vector<Eigen::MatrixXd>* truth, const std::string& folder,
                  const std::function<bool(double)>& progress) {
  if (static_cast<int>(solution.frames.size()) != r.numFrames()) throw core::Error("the take is not fully solved");
  core::OutputStaging stage(folder);
  core::Evaluation ev;
  const int nf = r.numFrames();
  stage.write("mesh.pc2", [&](std::ostream& o) {
    core::Pc2Header h;
    h.points = r.rig().numVertices();
    h.samples = nf;
    h.startFrame = static_cast<float>(r.take().frameNumbers.front());
    h.sampleRate = 1.0f;
    core::Pc2Writer writer(o, h);
    ev = core::evaluate(r, solution, truth, [&](int f, const Eigen::MatrixXd& mesh) {
      writer.write(mesh);
      if (progress && !progress(0.95 * (f + 1) / nf)) throw core::Cancelled();
    });
  });
  core::ReportTimings t;
  t.unaryMs = solution.unaryMs;
  t.solveMs = solution.solveMs;
  t.blendMs = ev.blendMs;
  stage.write("labels.csv", core::labelsCsvText(r, solution));
  stage.write("curves.csv", core::curvesCsvText(r, ev.curves));
  stage.write("report.json", core::reportJson(r, solution, ev, t).dump());
  stage.commit();
  if (progress) progress(1.0);
}

ExportJob::~ExportJob() {
  cancel();
  wait();
}

void ExportJob::start(const core::Retargeter& r, core::TakeSolution solution, const std::vector<Eigen::MatrixXd>* truth,
                      std::string folder) {
  wait();
  solution_ = std::move(solution);
  cancel_ = false;
  done_ = false;
  progress_ = 0.0;
  running_ = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    error_.clear();
    folder_ = folder;
  }
  thread_ = std::thread([this, &r, truth, folder] {
    std::string error;
    try {
      writeOutputs(r, solution_, truth, folder, [this](double x) {
        progress_ = x;
        return !cancel_.load();
      });
    } catch (const core::Cancelled&) {
      error = "export cancelled; " + folder + " was left as it was";
    } catch (const std::exception& e) {
      error = e.what();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = error;
    running_ = false;
    done_ = true;
  });
}

bool ExportJob::finished(std::string& error, std::string& folder) {
  if (!done_.load()) return false;
  wait();
  std::lock_guard<std::mutex> lock(mutex_);
  error = error_;
  folder = folder_;
  done_ = false;
  return true;
}

void ExportJob::wait() {
  if (thread_.joinable()) thread_.join();
}

}  // namespace blendmap::studio

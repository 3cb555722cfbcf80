#include "app/studio/export_job.h"

#include "core/export/dcc_export.h"
#include "core/formats/pc2.h"
#include "core/pipeline/evaluation.h"
#include "core/pipeline/retarget_outputs.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace blendmap::studio {

std::string writeOutputs(const core::Retargeter& r, const core::TakeSolution& solution,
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
  // The DCC files beside them, as `blendmap retarget --export glb,anim,livelink` writes them (the MDD would repeat
  // mesh.pc2's hundreds of MB; `blendmap export --format mdd` makes it). A take at a rate Maya has no name for gets
  // no .anim, and the note says why.
  std::string notes;
  const core::RetargetFolder written = core::readRetargetFolder(folder);
  const std::vector<std::string> formats = {"glb", "livelink", "anim"};
  for (size_t i = 0; i < formats.size(); ++i) {
    const std::string path = folder + "/" + core::dccExportFileName(formats[i]);
    try {
      core::exportRetargetFolder(written, r.rig(), formats[i], path);
      notes += (notes.empty() ? "" : ", ") + core::dccExportFileName(formats[i]);
    } catch (const core::Error& e) {
      if (formats[i] != "anim") throw;
      notes += std::string(notes.empty() ? "" : ", ") + "no .anim (" + e.what() + ")";
    }
    if (progress && !progress(0.95 + 0.05 * static_cast<double>(i + 1) / (formats.size() + 1))) throw core::Cancelled();
  }
  // The local mapping itself as split shapes (result_split.glb, `export --split features`): what plays back as
  // mesh.pc2 in any glTF client. The global solve has none (its curves are exact), a dense take too many.
  if (solution.params.solver != core::SolverKind::Global) {
    core::DccExportSettings split;
    split.split = "features";
    try {
      core::exportRetargetFolder(written, r.rig(), "glb", folder + "/result_split.glb", split);
      notes += ", result_split.glb";
    } catch (const core::Error& e) {
      notes += std::string(", no result_split.glb (") + e.what() + ")";
    }
  }
  if (progress) progress(1.0);
  return notes;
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
    notes_.clear();
    folder_ = folder;
  }
  thread_ = std::thread([this, &r, truth, folder] {
    std::string error;
    try {
      const std::string notes = writeOutputs(r, solution_, truth, folder, [this](double x) {
        progress_ = x;
        return !cancel_.load();
      });
      std::lock_guard<std::mutex> lock(mutex_);
      notes_ = notes;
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

bool ExportJob::finished(std::string& error, std::string& folder, std::string* notes) {
  if (!done_.load()) return false;
  wait();
  std::lock_guard<std::mutex> lock(mutex_);
  error = error_;
  folder = folder_;
  if (notes) *notes = notes_;
  done_ = false;
  return true;
}

void ExportJob::wait() {
  if (thread_.joinable()) thread_.join();
}

}  // namespace blendmap::studio

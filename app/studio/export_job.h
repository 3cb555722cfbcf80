#pragma once
// Export from the studio: the same four files `blendmap retarget` writes (labels.csv, curves.csv, mesh.pc2,
// report.json), staged and moved into place together (core/util/atomic_file.h), then the DCC files beside them
// (result.glb, result_livelink.csv, result.anim, and result_split.glb: split shapes by features;
// core/export/dcc_export.h), on a worker thread with progress. The mesh cache is streamed frame by frame through
// core::evaluate, which is where the progress comes from.

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/retarget/retargeter.h"

namespace blendmap::studio {

/// Writes the outputs of a solved take into `folder` on the calling thread and returns which DCC files were written
/// (or why the .anim was not). `progress` (0..1) may return false to cancel, which leaves the folder as it was (the
/// four result files) or without the DCC files not yet written. Throws core::Error on failure.
std::string writeOutputs(const core::Retargeter& r, const core::TakeSolution& solution,
                         const std::vector<Eigen::MatrixXd>* truth, const std::string& folder,
                         const std::function<bool(double)>& progress = {});

class ExportJob {
 public:
  ~ExportJob();
  /// Starts writing on a worker thread; `r`, `solution` and `truth` must stay valid until it finishes.
  void start(const core::Retargeter& r, core::TakeSolution solution, const std::vector<Eigen::MatrixXd>* truth,
             std::string folder);
  bool running() const { return running_.load(); }
  double progress() const { return progress_.load(); }
  /// After it finished: "" on success, else the error; `notes` gets writeOutputs' line. Then cleared.
  bool finished(std::string& error, std::string& folder, std::string* notes = nullptr);
  void cancel() { cancel_ = true; }
  void wait();

 private:
  std::thread thread_;
  std::atomic<bool> running_{false}, done_{false}, cancel_{false};
  std::atomic<double> progress_{0.0};
  std::mutex mutex_;
  std::string notes_;
  std::string error_, folder_;
  core::TakeSolution solution_;
};

}  // namespace blendmap::studio

#pragma once
// The input side of `pgdvio run`: with more than one thread the dataset is read and decoded
// ahead on a reader thread (PrefetchSource); with one, on the estimator's thread as before.
// Either way each next() is timed for `run --profile`.
#include <memory>

#include "pgdvio/core/dataset_source.hpp"
#include "pgdvio/io/folder_source.hpp"
#include "pgdvio/io/prefetch_source.hpp"
#include "pgdvio/io/source_profile.hpp"

namespace pgdvio::app {

class RunInput {
 public:
  /// `threads` ≥ 2: a reader thread decodes ahead, and runs `prepare` on each frame; 1:
  /// everything on the calling thread (`prepare` unused).
  RunInput(std::unique_ptr<DatasetSource> source, int threads, const PrefetchOptions& prefetch = {},
           FramePrepareFn prepare = {});

  DatasetSource& source() { return prefetch_ ? static_cast<DatasetSource&>(*prefetch_) : *timed_; }
  bool reader_thread() const { return prefetch_ != nullptr; }
  /// Times so far (complete at the end of the stream).
  SourceProfile profile() const { return prefetch_ ? prefetch_->profile() : timed_->profile(); }
  /// Read/decode split of a folder dataset, at the end of the stream; nullptr for other sources.
  const DecodeTimes* decode_times() const;

 private:
  std::unique_ptr<PrefetchSource> prefetch_;
  std::unique_ptr<TimedSource> timed_;
  const FolderSource* folder_ = nullptr;
};

}  // namespace pgdvio::app

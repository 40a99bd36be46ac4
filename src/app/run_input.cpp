#include "run_input.hpp"

namespace pgdvio::app {

RunInput::RunInput(std::unique_ptr<DatasetSource> source, int threads, const PrefetchOptions& prefetch,
                   FramePrepareFn prepare) {
  folder_ = dynamic_cast<const FolderSource*>(source.get());
  if (threads > 1)
    prefetch_ = std::make_unique<PrefetchSource>(std::move(source), prefetch, std::move(prepare));
  else
    timed_ = std::make_unique<TimedSource>(std::move(source));
}

const DecodeTimes* RunInput::decode_times() const { return folder_ ? &folder_->decode_times() : nullptr; }

}  // namespace pgdvio::app

#include "host/import/import_run.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>
#include <string_view>
#include <unordered_set>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/base/thread_pool.h"
#include "host/hdf5/atomic_output.h"
#include "host/hdf5/corpus_writer.h"
#include "host/hdf5/partial_file_lock.h"
#include "host/hdf5/same_file.h"
#include "engine/import/captions.h"
#include "host/import/import_fingerprint.h"
#include "engine/import/source_readers.h"
#include "host/pipeline/progress.h"

namespace kpe {
namespace {

// What reading one file gave: its motions and, for each, why it cannot be
// a person's motion (when checked); or why the file could not be read.
struct FileResult {
  std::vector<ImportedMotion> motions;
  std::vector<std::optional<std::string>> implausible;
  std::optional<std::string> error;
};

// Files read at once, per thread: enough to keep every thread busy while
// bounding the motions held before they are appended.
constexpr int64_t kFilesPerThread = 4;

// A resumable import checkpoints at least this often, so that an
// interruption loses little work; the checkpoint writes only what is new,
// and its two fsyncs are few against the seconds between them.
constexpr double kCheckpointSeconds = 2.0;

class CorpusAppender {
 public:
  // `fingerprint`: that of a resumable import, empty otherwise.
  CorpusAppender(const ImportRequest& request, ImportSummary& summary, std::vector<std::string> fingerprint)
      : request_(request), summary_(summary), fingerprint_(std::move(fingerprint)) {}

  // Continues the partial file as its last checkpoint left it: the corpus
  // and what the import recorded beside it.
  void resume() {
    writer_.emplace(CorpusWriter::reopen_resumable(request_.output, request_.force));
    header_ = writer_->header();
    names_.insert(writer_->names().begin(), writer_->names().end());
    summary_.sequences = writer_->sequences();
    summary_.frames = writer_->frames();
    const std::vector<std::string> names = writer_->string_dataset(kImportErrorNames);
    const std::vector<std::string> reasons = writer_->string_dataset(kImportErrorReasons);
    for (size_t i = 0; i < names.size() && i < reasons.size(); ++i) summary_.failures.push_back({names[i], reasons[i]});
    summary_.notes = writer_->string_dataset(kImportNotes);
    texts_all_ = writer_->string_dataset(kTextsAll);
    any_second_caption_ = !texts_all_.empty();
    // Without /texts_all every sequence had at most one caption: its text.
    if (!any_second_caption_) texts_all_.assign(writer_->texts().begin(), writer_->texts().end());
  }

  // Appends `motion`, or records why it cannot be part of the corpus.
  void add(const SourceFile& file, ImportedMotion& motion) {
    try {
      if (names_.contains(motion.name))
        throw InputError(file.path.string() + ": motion name " + shown_text(motion.name) + " is already in the corpus");
      if (!writer_) open(motion);
      if (motion.skeleton != header_.skeleton || motion.num_joints != header_.num_joints)
        throw InputError(file.path.string() + ": skeleton " + motion.skeleton + " with " +
                         std::to_string(motion.num_joints) + " joints differs from the corpus's " +
                         header_.skeleton + " with " + std::to_string(header_.num_joints) +
                         " (import one skeleton per corpus)");
      try {
        writer_->append(motion.name, motion.joints, motion.fps,
                        motion.captions.empty() ? std::optional<std::string>{} : motion.captions.front());
      } catch (const InputError& e) {
        // The writer names the output; the reason belongs to the source.
        std::string_view reason = e.what();
        if (reason.starts_with(request_.output + ": ")) reason.remove_prefix(request_.output.size() + 2);
        throw InputError(file.path.string() + ": " + std::string(reason));
      }
      // A note is kept once however many files it concerns (a body model
      // with fewer shape directions than every AMASS file), so without the
      // file's name.
      const std::string own_prefix = file.path.string() + ": ";
      for (std::string_view note : motion.notes) {
        if (note.starts_with(own_prefix)) note.remove_prefix(own_prefix.size());
        if (std::find(summary_.notes.begin(), summary_.notes.end(), note) == summary_.notes.end())
          summary_.notes.emplace_back(note);
      }
      names_.insert(motion.name);
      std::string all;
      for (const std::string& caption : motion.captions) all += (all.empty() ? "" : "\n") + caption;
      texts_all_.push_back(std::move(all));
      any_second_caption_ |= motion.captions.size() > 1;
      ++summary_.sequences;
      summary_.frames += motion.frames();
    } catch (const InputError& e) {
      fail(motion.name, e.what());
    }
  }

  // Name and reason are kept as an error line shows them: /import_errors is
  // read as UTF-8, which a file name or a file's content need not be.
  void fail(const std::string& name, const std::string& reason) {
    if (request_.strict) give_up(reason);
    summary_.failures.push_back({one_line(name), one_line(reason)});
  }

  // Resumable imports: the corpus so far, with `done` files of the walk.
  // Before the first motion there is no file yet: those files are read again.
  void checkpoint(int64_t done) {
    if (!writer_) return;
    store_records();
    writer_->checkpoint(done);
  }

  void commit() {
    if (summary_.sequences == 0)
      give_up(request_.output + ": no motion could be imported (" + std::to_string(summary_.failures.size()) +
              " of " + std::to_string(summary_.files) + " files failed" +
              (summary_.failures.empty() ? "" : ", the first: " + summary_.failures.front().reason) + ")");
    store_records();
    writer_->commit();
    summary_.skeleton = header_.skeleton;
  }

 private:
  // The import fails for its sources, which running it again would not
  // change: a partial file is not worth keeping either.
  [[noreturn]] void give_up(const std::string& reason) {
    if (request_.resume) {
      writer_.reset();
      std::error_code ec;
      std::filesystem::remove(partial_path(request_.output), ec);
    }
    throw InputError(reason);
  }

  // The import's own datasets as they stand (each only grows).
  void store_records() {
    if (!summary_.failures.empty()) {
      std::vector<std::string> names, reasons;
      for (const ImportFailure& f : summary_.failures) names.push_back(f.name), reasons.push_back(f.reason);
      writer_->set_string_dataset(kImportErrorNames, std::move(names));
      writer_->set_string_dataset(kImportErrorReasons, std::move(reasons));
    }
    if (!summary_.notes.empty()) writer_->set_string_dataset(kImportNotes, summary_.notes);
    if (any_second_caption_) writer_->set_string_dataset(kTextsAll, texts_all_);
  }

  void open(const ImportedMotion& first) {
    header_.skeleton = first.skeleton;
    header_.num_joints = first.num_joints;
    header_.fps = first.fps;
    if (request_.resume)
      writer_.emplace(CorpusWriter::create_resumable(request_.output, header_, request_.force, fingerprint_));
    else
      writer_.emplace(request_.output, header_, request_.force);
  }

  const ImportRequest& request_;
  ImportSummary& summary_;
  std::vector<std::string> fingerprint_;
  CorpusHeader header_;  // metres and z up: readers convert
  std::optional<CorpusWriter> writer_;
  std::unordered_set<std::string> names_;
  std::vector<std::string> texts_all_;  // per sequence: every caption, one a line
  bool any_second_caption_ = false;
};

}  // namespace

ImportSummary run_import(const ImportRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  // Refuses an output that is one of the inputs, an existing output
  // (without --force) or an unwritable folder before any file is read.
  const std::vector<SourceFile> files =
      list_source_files(request.sources, source_extensions(request.options.format));
  std::vector<std::string> inputs{request.texts, request.options.map_file, request.options.body_model,
                                  request.options.mean, request.options.std};
  for (const SourceFile& f : files) inputs.push_back(f.path.string());
  check_output_is_not_input(request.output, inputs);
  { AtomicOutput check(request.output, request.force); }
  if (request.resume) check_partial_name(request.output);
  const CaptionSource captions(request.texts);
  const SourceReader reader(request.options);
  if (files.empty()) throw InputError("import: no motion files in the given sources");

  ImportSummary summary;
  summary.files = static_cast<int64_t>(files.size());
  const std::string partial = partial_path(request.output);
  std::vector<std::string> fingerprint;
  std::optional<ResumeRecord> record;
  // Held until the run ends, whatever it does with the partial file: a live
  // import's partial is neither continued, replaced nor removed by another.
  std::optional<PartialFileLock> partial_lock;
  if (request.resume) {
    partial_lock.emplace(request.output);
    fingerprint = import_fingerprint(request, files, captions);
    try {
      record = read_resume_record(request.output);
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()) + " (--force without --resume removes it)");
    }
    // One interrupted before its first checkpoint holds nothing: started again.
    if (record && record->fingerprint.empty()) record.reset();
    if (record) check_same_import(partial, record->fingerprint, fingerprint);
  } else if (std::error_code ec; std::filesystem::exists(partial, ec)) {
    if (request.force) {
      partial_lock.emplace(request.output);
      std::filesystem::remove(partial, ec);
      std::filesystem::remove(resumed_copy_path(request.output), ec);
    } else {
      summary.partial_left = partial + ": partial file of an interrupted import left as it is (--resume continues it, --force removes it)";
    }
  }

  ThreadPool pool(request.threads);
  CorpusAppender corpus(request, summary, std::move(fingerprint));
  if (record) {
    corpus.resume();
    summary.resumed_files = std::min(record->done, summary.files);
  }
  Progress progress("import", summary.files, request.quiet, "files");
  progress.advance(summary.resumed_files);
  const int64_t window = kFilesPerThread * pool.threads();
  int64_t last_checkpoint = summary.resumed_files;
  auto checkpoint_time = std::chrono::steady_clock::now();
  for (int64_t first = summary.resumed_files; first < summary.files; first += window) {
    const int64_t count = std::min(window, summary.files - first);
    std::vector<FileResult> results(count);
    pool.parallel_for(count, 1, [&](int64_t begin, int64_t end) {
      for (int64_t i = begin; i < end; ++i) {
        const SourceFile& file = files[first + i];
        try {
          results[i].motions = reader.read(file);
          const bool several = results[i].motions.size() > 1;
          for (ImportedMotion& m : results[i].motions) {
            if (m.captions.empty()) m.captions = captions.captions(m.name, file.path);
            results[i].implausible.push_back(
                request.check_plausibility ? implausible_motion(m, file.path.string(), several) : std::nullopt);
          }
        } catch (const InputError& e) {
          results[i].error = e.what();
        }
      }
    });
    for (int64_t i = 0; i < count; ++i) {
      const SourceFile& file = files[first + i];
      if (results[i].error)
        corpus.fail(file.name, *results[i].error);
      else
        for (size_t k = 0; k < results[i].motions.size(); ++k)
          if (results[i].implausible[k])
            corpus.fail(results[i].motions[k].name, *results[i].implausible[k]);
          else
            corpus.add(file, results[i].motions[k]);
    }
    progress.advance(count);
    const int64_t done = first + count;
    const auto now = std::chrono::steady_clock::now();
    if (request.resume && (done - last_checkpoint >= request.checkpoint_files ||
                           std::chrono::duration<double>(now - checkpoint_time).count() >= kCheckpointSeconds)) {
      corpus.checkpoint(done);
      last_checkpoint = done;
      checkpoint_time = now;
    }
    if (request.after_files) request.after_files(done);
  }
  corpus.commit();
  progress.finish();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace kpe

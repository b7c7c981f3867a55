#include "sim/app/results.h"

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "render/image.h"
#include "sim/pipeline/experiment_csv.h"
#include "sim/pipeline/experiment_summary.h"

namespace mtp::sim {

namespace {

// A CSV file in the staging folder, filled through a buffer.
class CsvFile {
 public:
  CsvFile(ResultsDir& dir, const std::string& name, const std::string& header)
      : name_((dir.final_dir() / name).string()), path_(dir.staged(name)) {
    file_ = std::fopen(path_.c_str(), "wb");
    if (!file_) throw std::runtime_error("cannot write '" + name_ + "'");
    buf_.reserve(kBuffer + 4096);
    buf_ = header;
  }
  ~CsvFile() {
    if (file_) std::fclose(file_);
  }
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  std::string& buffer() { return buf_; }
  void maybe_flush() {
    if (buf_.size() >= kBuffer) flush();
  }
  void close() {
    flush();
    const int rc = std::fclose(file_);
    file_ = nullptr;
    if (rc != 0) throw std::runtime_error("cannot write '" + name_ + "' (disk full?)");
  }

 private:
  static constexpr std::size_t kBuffer = std::size_t{1} << 20;
  void flush() {
    if (!buf_.empty() && std::fwrite(buf_.data(), 1, buf_.size(), file_) != buf_.size())
      throw std::runtime_error("cannot write '" + name_ + "' (disk full?)");
    buf_.clear();
  }
  std::string name_;
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  std::string buf_;
};

class CsvOutput final : public ExperimentOutput {
 public:
  CsvOutput(const ExperimentSpec& spec, ResultsDir& dir) : dir_(dir) {
    if (spec.frames_csv)
      frames_ = std::make_unique<CsvFile>(dir, "frames.csv", frames_csv_header(spec.render.drawn()));
    if (spec.bands_csv) bands_ = std::make_unique<CsvFile>(dir, "bands.csv", kBandsCsvHeader);
  }
  void frame(const DisplayedFrame& d) override {
    if (!frames_) return;
    append_csv(frames_->buffer(), d);
    frames_->maybe_flush();
  }
  void images(const RefreshImages& i) override {
    const std::string stem = "refresh_" + std::to_string(i.refresh) + "_";
    render::write_image(dir_.staged(stem + "panel.png"), i.panel);
    render::write_image(dir_.staged(stem + "ideal.png"), i.ideal);
    render::write_image(dir_.staged(stem + "error.png"), i.heat);
    render::write_depth(dir_.staged(stem + "depth.exr"), i.depth);
  }
  void band(const BandRow& b) override {
    if (!bands_) return;
    append_csv(bands_->buffer(), b);
    bands_->maybe_flush();
  }
  void close() {
    if (frames_) frames_->close();
    if (bands_) bands_->close();
  }

 private:
  ResultsDir& dir_;
  std::unique_ptr<CsvFile> frames_, bands_;
};

}  // namespace

ExperimentResult run_into(const ExperimentSpec& spec, ResultsDir& out, const TimelineTarget* timeline) {
  CsvOutput csv(spec, out);
  ExperimentResult r = run_experiment(spec, csv, timeline);
  csv.close();
  return r;
}

void finish_results(const ExperimentSpec& spec, const ExperimentResult& r, ResultsDir& out) {
  if (spec.rows_csv) out.write("rows.csv", rows_csv(r));
  // Last, listing every file: summary.json is the marker that lets a later run replace this folder.
  nlohmann::json summary = summary_json(spec, r);
  std::vector<std::string> files = out.written();
  files.push_back("summary.json");
  summary["files"] = files;
  out.write("summary.json", summary.dump(2) + "\n");
  out.commit();
}

void write_results(const ExperimentSpec& spec, const ExperimentResult& r, ResultsDir& out) {
  if (spec.frames_csv) out.write("frames.csv", frames_csv(r));
  if (spec.bands_csv) out.write("bands.csv", bands_csv(r));
  finish_results(spec, r, out);
}

void write_results(const ExperimentSpec& spec, const ExperimentResult& r, const std::filesystem::path& dir) {
  ResultsDir out(dir, spec.inputs);
  write_results(spec, r, out);
}

}  // namespace mtp::sim

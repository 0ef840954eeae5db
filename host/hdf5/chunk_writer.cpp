#include "host/hdf5/chunk_writer.h"

#include <algorithm>
#include <memory>

#include "engine/base/error.h"
#include "host/hdf5/h5.h"

namespace kpe {

ParallelChunkWriter::ParallelChunkWriter(std::vector<ChunkTarget> targets, int64_t chunk_rows,
                                         int64_t width, bool growable, ThreadPool& pool,
                                         std::string context)
    : targets_(std::move(targets)),
      chunk_rows_(chunk_rows),
      width_(width),
      growable_(growable),
      pool_(pool),
      context_(std::move(context)),
      // Two chunks waiting per thread keep every thread busy while bounding
      // the memory held by chunks in flight.
      max_in_flight_(static_cast<size_t>(pool.threads()) * 3) {
  free_buffers_.resize(targets_.size());
}

ParallelChunkWriter::~ParallelChunkWriter() {
  // The jobs use this writer: those not started return at once, the others
  // finish before it goes.
  stopping_ = true;
  for (std::future<void>& job : in_flight_) job.wait();
}

void ParallelChunkWriter::submit(int64_t index, int64_t rows, std::vector<std::vector<uint8_t>> raw) {
  while (in_flight_.size() >= max_in_flight_) retire_oldest();
  auto job = std::make_shared<Job>(Job{index, rows, std::move(raw)});
  in_flight_.push_back(pool_.submit([this, job] {
    if (!stopping_) store(*job);
  }));
}

std::vector<uint8_t> ParallelChunkWriter::take_buffer(size_t t) {
  {
    std::lock_guard lock(buffers_mutex_);
    if (!free_buffers_[t].empty()) {
      std::vector<uint8_t> buffer = std::move(free_buffers_[t].back());
      free_buffers_[t].pop_back();
      buffer.resize(targets_[t].chunk_bytes);
      return buffer;
    }
  }
  return std::vector<uint8_t>(targets_[t].chunk_bytes);
}

void ParallelChunkWriter::recycle(size_t t, std::vector<uint8_t>&& buffer) {
  if (buffer.capacity() < targets_[t].chunk_bytes) return;
  std::lock_guard lock(buffers_mutex_);
  if (free_buffers_[t].size() <= max_in_flight_) free_buffers_[t].push_back(std::move(buffer));
}

void ParallelChunkWriter::finish() {
  while (!in_flight_.empty()) retire_oldest();
}

void ParallelChunkWriter::retire_oldest() {
  std::future<void> oldest = std::move(in_flight_.front());
  in_flight_.pop_front();
  oldest.get();
}

void ParallelChunkWriter::store(Job& job) {
  std::vector<std::vector<uint8_t>> encoded;
  encoded.reserve(targets_.size());
  for (size_t t = 0; t < targets_.size(); ++t) encoded.push_back(targets_[t].encode(job.raw[t]));

  const hsize_t offset[2] = {static_cast<hsize_t>(job.index * chunk_rows_), 0};
  const int64_t end_row = job.index * chunk_rows_ + job.rows;
  {
    Hdf5Lock lock;
    if (growable_ && end_row > extent_rows_) {
      const hsize_t dims[2] = {static_cast<hsize_t>(end_row), static_cast<hsize_t>(width_)};
      for (const ChunkTarget& target : targets_)
        check_h5(H5Dset_extent(target.dataset, dims), context_, "cannot extend dataset");
      extent_rows_ = end_row;
    }
    for (size_t t = 0; t < targets_.size(); ++t)
      check_h5(H5Dwrite_chunk(targets_[t].dataset, H5P_DEFAULT, 0, offset, encoded[t].size(),
                              encoded[t].data()),
               context_, "cannot write chunk at row " + std::to_string(offset[0]));
  }
  for (size_t t = 0; t < targets_.size(); ++t) {
    recycle(t, std::move(job.raw[t]));
    recycle(t, std::move(encoded[t]));
  }
}

}  // namespace kpe

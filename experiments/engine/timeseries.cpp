#include "experiments/engine/timeseries.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace biped {

namespace {

constexpr std::array<const char*, kTimeseriesVectors> kVectorNames{
    "q", "q_d", "qdot", "qdot_d", "tau", "tau_commanded", "gamma", "gamma_hat", "weight_norm"};

// SampleRecord's vectors in TimeseriesVector order.
constexpr std::array<VectorN SampleRecord::*, kTimeseriesVectors> kVectorMembers{
    &SampleRecord::q,   &SampleRecord::q_d,   &SampleRecord::qdot,      &SampleRecord::qdot_d,     &SampleRecord::tau,
    &SampleRecord::tau_commanded, &SampleRecord::gamma, &SampleRecord::gamma_hat, &SampleRecord::weight_norm};

}  // namespace

int TimeseriesRow::entries(TimeseriesVector v) const { return series_->entries_[static_cast<int>(v)]; }

double TimeseriesRow::at(TimeseriesVector v, int j) const { return row_[series_->offsets_[static_cast<int>(v)] + j]; }

int TimeseriesRow::diagnostics() const { return series_->diagnostics_; }

double TimeseriesRow::diagnostic(int k) const { return row_[series_->diagnostics_offset_ + k]; }

SampleRecord TimeseriesRow::record() const {
  SampleRecord r;
  r.t = t();
  r.step = step();
  r.stance = stance();
  r.toe_moment_required = toeMomentRequired();
  r.pivot_world = pivotWorld();
  r.contact_force_N = contactForce();
  for (int v = 0; v < kTimeseriesVectors; ++v)
    r.*kVectorMembers[v] = Eigen::Map<const Eigen::VectorXd>(row_ + series_->offsets_[v], series_->entries_[v]);
  r.diagnostics.assign(row_ + series_->diagnostics_offset_, row_ + series_->diagnostics_offset_ + series_->diagnostics_);
  return r;
}

void Timeseries::reserve(std::size_t rows) {
  reserved_rows_ = rows;
  if (width_ > 0) values_.reserve(rows * width_);
}

void Timeseries::append(double t, int step, Stance stance, double toe_moment_required, const Point2& pivot_world,
                        const Point2& contact_force_N, const std::array<const VectorN*, kTimeseriesVectors>& vectors,
                        const std::vector<double>& diagnostics) {
  if (width_ == 0) {
    int offset = kScalars;
    for (int v = 0; v < kTimeseriesVectors; ++v) {
      entries_[v] = static_cast<int>(vectors[v]->size());
      offsets_[v] = offset;
      offset += entries_[v];
    }
    diagnostics_ = static_cast<int>(diagnostics.size());
    diagnostics_offset_ = offset;
    width_ = static_cast<std::size_t>(offset + diagnostics_);
    values_.reserve(reserved_rows_ * width_);
  }
  const auto refuse = [&](const char* field, long has, long rows_have) {
    throw std::invalid_argument("a time-series record with " + std::to_string(has) + " entries of " + field +
                                " where the series' rows have " + std::to_string(rows_have) +
                                " (every record of a run has the sizes of its first)");
  };
  for (int v = 0; v < kTimeseriesVectors; ++v)
    if (vectors[v]->size() != entries_[v]) refuse(kVectorNames[v], vectors[v]->size(), entries_[v]);
  if (static_cast<int>(diagnostics.size()) != diagnostics_)
    refuse("diagnostics", static_cast<long>(diagnostics.size()), diagnostics_);
  const std::size_t begin = values_.size();
  values_.resize(begin + width_);
  double* row = values_.data() + begin;
  row[0] = t;
  row[1] = step;
  row[2] = stance == Stance::Right ? 0.0 : 1.0;
  row[3] = toe_moment_required;
  row[4] = pivot_world.x();
  row[5] = pivot_world.y();
  row[6] = contact_force_N.x();
  row[7] = contact_force_N.y();
  for (int v = 0; v < kTimeseriesVectors; ++v) std::copy_n(vectors[v]->data(), entries_[v], row + offsets_[v]);
  std::copy(diagnostics.begin(), diagnostics.end(), row + diagnostics_offset_);
  ++rows_;
}

void Timeseries::push_back(const SampleRecord& r) {
  std::array<const VectorN*, kTimeseriesVectors> vectors{};
  for (int v = 0; v < kTimeseriesVectors; ++v) vectors[v] = &(r.*kVectorMembers[v]);
  append(r.t, r.step, r.stance, r.toe_moment_required, r.pivot_world, r.contact_force_N, vectors, r.diagnostics);
}

}  // namespace biped

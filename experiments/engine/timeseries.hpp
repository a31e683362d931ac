// A run's time series in memory: one row of doubles a record, its fields at offsets fixed for the
// run by the first record (the robot's coordinates, the controller's outputs and diagnostics), in
// one buffer that the recorder reserves before the run and appends to in place. As a SampleRecord
// a record is 1.3 kB (nine vectors at their 16-entry capacity, its diagnostics on the heap); a row
// holds the entries used (72 doubles for the nine-link robot under CTC), so a run writes under half
// the memory and allocates nothing per record. A writer of every row reads it in place
// (TimeseriesRow: the schema's columns, run_outputs.hpp); reports and tests take a SampleRecord,
// made on access: `series[i]`, `front()`, `back()` and iteration give values, so a const reference
// to one lives as long as the reference, while a pointer to one dangles after its statement.
#pragma once

#include "experiments/engine/sample_record.hpp"

#include <array>
#include <cstddef>
#include <iterator>
#include <memory>
#include <utility>
#include <vector>

namespace biped {

// The vector fields of a record, in SampleRecord's order.
enum class TimeseriesVector { Q, QDesired, Qdot, QdotDesired, Tau, TauCommanded, Gamma, GammaHat, WeightNorm };
inline constexpr int kTimeseriesVectors = 9;

class Timeseries;

// std::allocator whose value-less construct() leaves a double uninitialised, so that growing the
// rows by one does not zero what append() writes at once.
template <class T>
struct UninitialisedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitialisedAllocator<U>;
  };
  UninitialisedAllocator() = default;
  template <class U>
  UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

// One row, read in place (valid while its series is neither changed nor moved).
class TimeseriesRow {
 public:
  TimeseriesRow(const Timeseries& series, const double* row) : series_(&series), row_(row) {}
  double t() const { return row_[0]; }
  int step() const { return static_cast<int>(row_[1]); }
  Stance stance() const { return row_[2] == 0.0 ? Stance::Right : Stance::Left; }
  double toeMomentRequired() const { return row_[3]; }
  Point2 pivotWorld() const { return {row_[4], row_[5]}; }
  Point2 contactForce() const { return {row_[6], row_[7]}; }
  int entries(TimeseriesVector v) const;
  double at(TimeseriesVector v, int j) const;  // entry j < entries(v)
  int diagnostics() const;
  double diagnostic(int k) const;  // k < diagnostics()
  SampleRecord record() const;

 private:
  const Timeseries* series_;
  const double* row_;
};

class Timeseries {
 public:
  // The records as SampleRecord values, made on access.
  class const_iterator {
   public:
    using iterator_category = std::random_access_iterator_tag;
    using value_type = SampleRecord;
    using difference_type = std::ptrdiff_t;
    using reference = SampleRecord;
    struct Arrow {
      SampleRecord record;
      const SampleRecord* operator->() const { return &record; }
    };
    using pointer = Arrow;
    const_iterator() = default;
    const_iterator(const Timeseries* series, difference_type i) : series_(series), i_(i) {}
    SampleRecord operator*() const { return (*series_)[static_cast<std::size_t>(i_)]; }
    Arrow operator->() const { return {**this}; }
    SampleRecord operator[](difference_type k) const { return *(*this + k); }
    const_iterator& operator++() { return *this += 1; }
    const_iterator operator++(int) { const_iterator old = *this; *this += 1; return old; }
    const_iterator& operator--() { return *this += -1; }
    const_iterator operator--(int) { const_iterator old = *this; *this += -1; return old; }
    const_iterator& operator+=(difference_type k) { i_ += k; return *this; }
    const_iterator& operator-=(difference_type k) { i_ -= k; return *this; }
    friend const_iterator operator+(const_iterator a, difference_type k) { return a += k; }
    friend const_iterator operator+(difference_type k, const_iterator a) { return a += k; }
    friend const_iterator operator-(const_iterator a, difference_type k) { return a -= k; }
    friend difference_type operator-(const const_iterator& a, const const_iterator& b) { return a.i_ - b.i_; }
    friend bool operator==(const const_iterator& a, const const_iterator& b) { return a.i_ == b.i_; }
    friend bool operator!=(const const_iterator& a, const const_iterator& b) { return a.i_ != b.i_; }
    friend bool operator<(const const_iterator& a, const const_iterator& b) { return a.i_ < b.i_; }
    friend bool operator>(const const_iterator& a, const const_iterator& b) { return a.i_ > b.i_; }
    friend bool operator<=(const const_iterator& a, const const_iterator& b) { return a.i_ <= b.i_; }
    friend bool operator>=(const const_iterator& a, const const_iterator& b) { return a.i_ >= b.i_; }

   private:
    const Timeseries* series_ = nullptr;
    difference_type i_ = 0;
  };

  // Rows allocated with the first record, whose sizes set the row's layout.
  void reserve(std::size_t rows);
  // Appends a record. The first sets how many entries each vector (in TimeseriesVector order) and
  // the diagnostics have; a later one with other sizes is refused (std::invalid_argument naming
  // the field and both sizes) and not appended.
  void append(double t, int step, Stance stance, double toe_moment_required, const Point2& pivot_world,
              const Point2& contact_force_N, const std::array<const VectorN*, kTimeseriesVectors>& vectors,
              const std::vector<double>& diagnostics);
  void push_back(const SampleRecord& r);

  std::size_t size() const { return rows_; }
  bool empty() const { return rows_ == 0; }
  TimeseriesRow row(std::size_t i) const { return {*this, values_.data() + i * width_}; }
  SampleRecord operator[](std::size_t i) const { return row(i).record(); }
  SampleRecord front() const { return (*this)[0]; }
  SampleRecord back() const { return (*this)[rows_ - 1]; }
  const_iterator begin() const { return {this, 0}; }
  const_iterator end() const { return {this, static_cast<const_iterator::difference_type>(rows_)}; }

 private:
  friend class TimeseriesRow;
  static constexpr int kScalars = 8;  // t, step, stance, toe moment, pivot x and y, force x and y

  std::array<int, kTimeseriesVectors> entries_{};
  std::array<int, kTimeseriesVectors> offsets_{};
  int diagnostics_ = 0;
  int diagnostics_offset_ = 0;
  std::size_t width_ = 0;  // doubles a row; 0 before the first record
  std::size_t reserved_rows_ = 0;
  std::size_t rows_ = 0;
  std::vector<double, UninitialisedAllocator<double>> values_;
};

}  // namespace biped

// The output pipeline every sampled AirSim sensor (GPS, barometer, magnetometer) shares:
// a frequency limiter decides when a new sample is taken (AirLib/include/common/
// FrequencyLimiter.hpp: the first interval is startup_delay when > 0, then 1 / frequency),
// each sample enters a delay line (common/DelayLine.hpp) and leaves it update_latency
// seconds later, and the sensor's output changes only at sample instants (it is the newest
// sample out of the delay line then; AirSim's BarometerSimple/GpsSimple/MagnetometerSimple
// update()). Time is integer nanoseconds, as AirSim's TTimePoint, so a 50 Hz sensor on
// 50 Hz world ticks fires on every tick with no rounding doubt.
//
// Differences from AirSim, both invisible at the default rates: the delay line releases
// every sample that is due on an update (AirSim one per update), and it is a fixed ring
// (sized at Init for one sample per world tick) so updates never allocate.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "counterswarm/common/check.h"

namespace counterswarm::world::sensors {

/// Seconds -> integer nanoseconds (rounded).
inline int64_t ToNanos(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e9)); }

/// AirSim's FrequencyLimiter on integer nanoseconds.
struct FrequencyLimiter {
  int64_t interval_ns = 0;
  int64_t startup_delay_ns = 0;
  int64_t last_ns = 0;
  bool startup_complete = false;
  bool interval_complete = false;

  /// AirSim's reset at time now_ns.
  void Reset(int64_t now_ns, double frequency_hz, double startup_delay_s) {
    interval_ns = ToNanos(1.0 / frequency_hz);
    startup_delay_ns = ToNanos(startup_delay_s);
    last_ns = now_ns;
    startup_complete = false;
    interval_complete = false;
  }
  /// A started limiter (startup delay already over), as if its last sample were at now_ns.
  void ResetStarted(int64_t now_ns, double frequency_hz) {
    Reset(now_ns, frequency_hz, 0.0);
    startup_complete = true;
  }
  void Update(int64_t now_ns) {
    const int64_t elapsed = now_ns - last_ns;
    if (!startup_complete) {
      if (startup_delay_ns > 0) {
        interval_complete = elapsed >= startup_delay_ns;
      } else {
        startup_complete = true;
      }
    }
    if (startup_complete) interval_complete = elapsed >= interval_ns;
    if (interval_complete) {
      last_ns = now_ns;
      startup_complete = true;
    }
  }
};

/// A fixed-capacity delay line of samples of type T (AirSim's DelayLine without the list).
template <class T>
class DelayLine {
 public:
  /// `capacity` = the most samples in flight (latency / sample period + 2).
  void Init(double delay_s, int capacity) {
    CS_DEMAND(capacity >= 1, "delay line capacity must be >= 1");
    delay_ns_ = ToNanos(delay_s);
    values_.assign(static_cast<size_t>(capacity), T{});
    times_.assign(static_cast<size_t>(capacity), 0);
    Clear();
  }
  /// Drops every sample in flight; the output becomes `output` (T{}: AirSim's reset).
  void Clear(const T& output = T{}) {
    head_ = 0;
    size_ = 0;
    output_ = output;
  }
  /// Enqueues a sample taken at now_ns. When full (never with Init's sizing) the oldest
  /// sample is dropped.
  void Push(const T& value, int64_t now_ns) {
    CS_ASSERT(!values_.empty());  // Init first
    const int cap = static_cast<int>(values_.size());
    if (size_ == cap) {
      head_ = (head_ + 1) % cap;
      --size_;
    }
    const int tail = (head_ + size_) % cap;
    values_[tail] = value;
    times_[tail] = now_ns;
    ++size_;
  }
  /// Releases every sample at least delay old; the newest released becomes the output.
  void Update(int64_t now_ns) {
    const int cap = static_cast<int>(values_.size());
    while (size_ > 0 && now_ns - times_[head_] >= delay_ns_) {
      output_ = values_[head_];
      head_ = (head_ + 1) % cap;
      --size_;
    }
  }
  const T& output() const { return output_; }
  int size() const { return size_; }
  /// Calls f(value, time_ns) for the samples in flight, oldest first (state hashes).
  template <class F>
  void ForEach(F&& f) const {
    const int cap = static_cast<int>(values_.size());
    for (int k = 0; k < size_; ++k) f(values_[(head_ + k) % cap], times_[(head_ + k) % cap]);
  }

 private:
  std::vector<T> values_;
  std::vector<int64_t> times_;
  int head_ = 0;
  int size_ = 0;
  int64_t delay_ns_ = 0;
  T output_{};
};

/// Limiter + delay line + the sensor output (what the API returns).
template <class T>
struct SamplePipeline {
  FrequencyLimiter limiter;
  DelayLine<T> delay;
  T output{};

  /// Sizes the delay line for one sample per tick of tick_ns.
  void Init(double latency_s, int64_t tick_ns) {
    delay.Init(latency_s, static_cast<int>(ToNanos(latency_s) / tick_ns) + 2);
  }
  /// AirSim's reset at now_ns with `sample` taken then: the delay line holds only it, the
  /// output is T{} (not valid) until the limiter's first interval (startup delay) is over.
  void ResetCold(int64_t now_ns, double frequency_hz, double startup_delay_s, const T& sample) {
    limiter.Reset(now_ns, frequency_hz, startup_delay_s);
    delay.Clear();
    delay.Push(sample, now_ns);
    output = T{};
  }
  /// A sensor that has been running: limiter started, the output is `sample` already and
  /// the delay line holds nothing older.
  void ResetHot(int64_t now_ns, double frequency_hz, const T& sample) {
    limiter.ResetStarted(now_ns, frequency_hz);
    delay.Clear(sample);
    output = sample;
  }
  /// After a teleport at now_ns: nothing sampled before it may come out. The delay line is
  /// flushed; a valid output is replaced by `sample` (taken at the new state) and stays
  /// until samples taken after the teleport come out; a sensor without output yet (cold
  /// start) holds `sample` in its delay line as at a reset. The limiter keeps its phase.
  void Flush(int64_t now_ns, const T& sample, bool output_valid) {
    if (output_valid) {
      delay.Clear(sample);
      output = sample;
    } else {
      delay.Clear();
      delay.Push(sample, now_ns);
    }
  }
  /// One update at now_ns; sample() is called (and its noise drawn) only at sample instants.
  template <class F>
  void Update(int64_t now_ns, F&& sample) {
    limiter.Update(now_ns);
    if (limiter.interval_complete) delay.Push(sample(), now_ns);
    delay.Update(now_ns);
    if (limiter.interval_complete) output = delay.output();
  }
};

}  // namespace counterswarm::world::sensors

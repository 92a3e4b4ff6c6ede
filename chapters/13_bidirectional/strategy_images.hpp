// strategy_images: one image per strategy (s, t), weighted and unweighted, as Veach's Figure 10.3
// shows them (1997, 10.3): --strategies-out DIR. Strategy (s, t) of paths with n = s + t vertices
// is image index(s, t); a weighted image holds sum_samples w C / samples of that strategy alone,
// so the weighted images of all strategies sum to the full image, and an unweighted one is what
// that strategy would render by itself (--strategy S,T; biased low where it is not complete).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/image/film.hpp"
#include "common/image/image.hpp"
#include "common/math.hpp"

namespace ris::ch13 {

// One pixel sample's contributions of the strategies with t >= 2 (they go to the sample's pixel).
struct StrategyValues {
  std::vector<Rgb> weighted, unweighted;
  explicit StrategyValues(int strategies = 0)
      : weighted(static_cast<size_t>(strategies)), unweighted(static_cast<size_t>(strategies)) {}
};

class StrategyImages {
 public:
  // Every strategy (s, t >= 1) of paths with at most max_depth scattering events; the t = 1
  // strategies' films keep splats.
  StrategyImages(int width, int height, int max_depth) : max_depth_(max_depth) {
    weighted_.resize(static_cast<size_t>(count(max_depth)));
    unweighted_.resize(weighted_.size());
    for (int n = 2; n <= max_depth + 2; ++n)
      for (int s = 0; s < n; ++s) {
        const Film::Splats splats = n - s == 1 ? Film::Splats::Yes : Film::Splats::No;
        const size_t i = static_cast<size_t>(index(s, n - s));
        weighted_[i] = std::make_unique<Film>(width, height, splats);
        unweighted_[i] = std::make_unique<Film>(width, height, splats);
      }
  }

  // Paths of n = 2 .. K + 2 vertices, n strategies each: sum_{n=2}^{K+2} n.
  static int count(int max_depth) { return (max_depth + 2) * (max_depth + 3) / 2 - 1; }
  int count() const { return count(max_depth_); }
  // The strategies of shorter paths first, then s = 0 .. n - 1.
  static int index(int s, int t) {
    const int n = s + t;
    return n * (n - 1) / 2 - 1 + s;
  }

  void start(StrategyValues& v) const {
    for (size_t i = 0; i < v.weighted.size(); ++i) v.weighted[i] = v.unweighted[i] = Rgb(0.0f);
  }
  void add(StrategyValues& v, int s, int t, const Rgb& unweighted, const Rgb& weighted,
           Vec2 film_pos) {
    const size_t i = static_cast<size_t>(index(s, t));
    if (t == 1) {
      unweighted_[i]->splat(film_pos, unweighted);
      weighted_[i]->splat(film_pos, weighted);
    } else {
      v.unweighted[i] += unweighted;
      v.weighted[i] += weighted;
    }
  }
  // The pixel sample's values of the t >= 2 strategies (t = 1 strategies only splat).
  void finish(const StrategyValues& v, int px, int py) {
    for (int n = 2; n <= max_depth_ + 2; ++n)
      for (int s = 0; s + 1 < n; ++s) {
        const size_t i = static_cast<size_t>(index(s, n - s));
        weighted_[i]->add_sample(px, py, v.weighted[i]);
        unweighted_[i]->add_sample(px, py, v.unweighted[i]);
      }
  }

  const Film& weighted(int s, int t) const { return *weighted_[static_cast<size_t>(index(s, t))]; }
  const Film& unweighted(int s, int t) const {
    return *unweighted_[static_cast<size_t>(index(s, t))];
  }
  int max_depth() const { return max_depth_; }

 private:
  int max_depth_;
  std::vector<std::unique_ptr<Film>> weighted_, unweighted_;
};

}  // namespace ris::ch13

#include "models/people/appearance.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "models/core/error.h"

namespace omnilrf::people {
namespace {

std::uint8_t Clamp8(double value) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
}

void RequireImage(const cv::Mat& image, int type, const char* what) {
  if (image.empty() || image.type() != type) {
    throw core::InvalidInput(std::string("people appearance: ") + what);
  }
}

void RequireMask(const cv::Mat& mask, const cv::Size& size) {
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != size)) {
    throw core::InvalidInput("people appearance: the mask must be 8-bit and of the image's size");
  }
}

}  // namespace

YCbCr ToYCbCr(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  const double rn = r / 255.0, gn = g / 255.0, bn = b / 255.0;
  return {16.0 + 65.481 * rn + 128.553 * gn + 24.966 * bn,
          128.0 - 37.797 * rn - 74.203 * gn + 112.0 * bn,
          128.0 + 112.0 * rn - 93.786 * gn - 18.214 * bn};
}

cv::Mat ToYCbCrImage(const cv::Mat& bgr) {
  RequireImage(bgr, CV_8UC3, "the colour image must be 8-bit BGR");
  cv::Mat out(bgr.size(), CV_8UC3);
  for (int row = 0; row < bgr.rows; ++row) {
    const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(row);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(row);
    for (int col = 0; col < bgr.cols; ++col) {
      const YCbCr c = ToYCbCr(in[col][2], in[col][1], in[col][0]);
      o[col] = {Clamp8(c.y), Clamp8(c.cb), Clamp8(c.cr)};
    }
  }
  return out;
}

void SkinOptions::Validate() const {
  constexpr std::string_view kOwner = "SkinOptions";
  core::RequireOption(cb_min <= cb_max, kOwner, "cb_min", cb_min, "<= cb_max");
  core::RequireOption(cr_min <= cr_max, kOwner, "cr_min", cr_min, "<= cr_max");
}

bool IsSkin(const YCbCr& colour, const SkinOptions& options) {
  return colour.cb >= options.cb_min && colour.cb <= options.cb_max &&
         colour.cr >= options.cr_min && colour.cr <= options.cr_max;
}

double SkinFraction(const cv::Mat& bgr, const cv::Mat& mask, const SkinOptions& options) {
  RequireImage(bgr, CV_8UC3, "the colour image must be 8-bit BGR");
  RequireMask(mask, bgr.size());
  options.Validate();
  std::int64_t skin = 0, total = 0;
  for (int row = 0; row < bgr.rows; ++row) {
    const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(row);
    const std::uint8_t* m = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(row);
    for (int col = 0; col < bgr.cols; ++col) {
      if (m != nullptr && m[col] == 0) continue;
      ++total;
      skin += IsSkin(ToYCbCr(in[col][2], in[col][1], in[col][0]), options);
    }
  }
  return total == 0 ? 0.0 : static_cast<double>(skin) / static_cast<double>(total);
}

std::uint8_t LbpCode(std::span<const std::uint8_t, 9> patch) {
  // I1 … I8 clockwise from the top left, as row-major indices of the 3×3 patch.
  constexpr int kNeighbour[8] = {0, 1, 2, 5, 8, 7, 6, 3};
  const std::uint8_t centre = patch[4];
  unsigned code = 0;
  for (int k = 0; k < 8; ++k) code |= static_cast<unsigned>(patch[kNeighbour[k]] >= centre) << k;
  return static_cast<std::uint8_t>(code);
}

cv::Mat LbpImage(const cv::Mat& gray) {
  RequireImage(gray, CV_8UC1, "the LBP image needs an 8-bit single-channel image");
  cv::Mat codes = cv::Mat::zeros(gray.size(), CV_8UC1);
  for (int row = 1; row + 1 < gray.rows; ++row) {
    const std::uint8_t* up = gray.ptr<std::uint8_t>(row - 1);
    const std::uint8_t* mid = gray.ptr<std::uint8_t>(row);
    const std::uint8_t* down = gray.ptr<std::uint8_t>(row + 1);
    std::uint8_t* out = codes.ptr<std::uint8_t>(row);
    for (int col = 1; col + 1 < gray.cols; ++col) {
      const std::array<std::uint8_t, 9> patch = {up[col - 1],   up[col],   up[col + 1],
                                                 mid[col - 1],  mid[col],  mid[col + 1],
                                                 down[col - 1], down[col], down[col + 1]};
      out[col] = LbpCode(patch);
    }
  }
  return codes;
}

Histogram ChannelHistogram(const cv::Mat& channel, const cv::Mat& mask) {
  RequireImage(channel, CV_8UC1, "a histogram needs an 8-bit single-channel image");
  RequireMask(mask, channel.size());
  Histogram h{};
  for (int row = 0; row < channel.rows; ++row) {
    const std::uint8_t* in = channel.ptr<std::uint8_t>(row);
    const std::uint8_t* m = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(row);
    for (int col = 0; col < channel.cols; ++col) {
      if (m == nullptr || m[col] != 0) h[in[col]] += 1.0;
    }
  }
  return h;
}

double BhattacharyyaCoefficient(const Histogram& a, const Histogram& b) {
  const double ta = std::accumulate(a.begin(), a.end(), 0.0);
  const double tb = std::accumulate(b.begin(), b.end(), 0.0);
  if (!(ta > 0.0) || !(tb > 0.0)) return 0.0;
  double bc = 0.0;
  for (size_t i = 0; i < a.size(); ++i) bc += std::sqrt(std::max(a[i], 0.0) * std::max(b[i], 0.0));
  return std::min(bc / std::sqrt(ta * tb), 1.0);
}

Appearance DescribeRegion(const cv::Mat& bgr, const cv::Rect& region, const cv::Mat& mask) {
  RequireImage(bgr, CV_8UC3, "the colour image must be 8-bit BGR");
  RequireMask(mask, bgr.size());
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  const cv::Rect inside = region & image;
  Appearance appearance;
  if (inside.area() == 0) return appearance;
  // The region with the ring of pixels around it, so that its border pixels have LBP neighbours.
  const cv::Rect grown =
      cv::Rect(inside.x - 1, inside.y - 1, inside.width + 2, inside.height + 2) & image;
  cv::Mat channels[3];
  cv::split(ToYCbCrImage(bgr(grown)), channels);
  const cv::Rect own(inside.x - grown.x, inside.y - grown.y, inside.width, inside.height);
  const cv::Mat own_mask = mask.empty() ? cv::Mat() : mask(inside);
  appearance.y = ChannelHistogram(channels[0](own), own_mask);
  appearance.cb = ChannelHistogram(channels[1](own), own_mask);
  appearance.cr = ChannelHistogram(channels[2](own), own_mask);
  // LBP codes of the region's pixels whose 3×3 neighbourhood lies in the image.
  const cv::Mat codes = LbpImage(channels[0]);
  cv::Mat lbp_mask = cv::Mat::zeros(grown.size(), CV_8UC1);
  const cv::Rect interior = own & cv::Rect(1, 1, grown.width - 2, grown.height - 2);
  if (interior.area() > 0) {
    if (own_mask.empty()) {
      lbp_mask(interior).setTo(255);
    } else {
      own_mask(interior - own.tl()).copyTo(lbp_mask(interior));
    }
  }
  appearance.lbp = ChannelHistogram(codes, lbp_mask);
  return appearance;
}

cv::Mat NormaliseRegionGain(const cv::Mat& bgr, const cv::Rect& region) {
  RequireImage(bgr, CV_8UC3, "the colour image must be 8-bit BGR");
  const cv::Rect inside = region & cv::Rect(0, 0, bgr.cols, bgr.rows);
  double sum = 0.0;
  for (int y = inside.y; y < inside.y + inside.height; ++y) {
    const auto* row = bgr.ptr<cv::Vec3b>(y);
    for (int x = inside.x; x < inside.x + inside.width; ++x) {
      sum += std::max({row[x][0], row[x][1], row[x][2]});
    }
  }
  cv::Mat out;
  const double mean = inside.area() > 0 ? sum / inside.area() : 0.0;
  bgr.convertTo(out, CV_8UC3, mean >= 1.0 ? 128.0 / mean : 1.0);
  return out;
}

std::array<double, 4> Similarity(const Appearance& a, const Appearance& b) {
  return {BhattacharyyaCoefficient(a.y, b.y), BhattacharyyaCoefficient(a.cb, b.cb),
          BhattacharyyaCoefficient(a.cr, b.cr), BhattacharyyaCoefficient(a.lbp, b.lbp)};
}

void TargetOptions::Validate() const {
  constexpr std::string_view kOwner = "TargetOptions";
  for (double t : thresholds) {
    core::RequireOption(t >= 0.0 && t <= 1.0, kOwner, "thresholds", t, "in [0, 1]");
  }
  core::RequireOption(gate_meters > 0.0, kOwner, "gate_meters", gate_meters, "> 0");
  core::RequireOption(gate_seconds >= 0.0, kOwner, "gate_seconds", gate_seconds, ">= 0");
}

TargetDatabase::TargetDatabase(const TargetOptions& options) : options_(options) {
  options_.Validate();
}

void TargetDatabase::Initialise(const TargetCandidate& target, double time_seconds) {
  target_ = target;
  last_seen_seconds_ = time_seconds;
  initialised_ = true;
}

std::optional<size_t> TargetDatabase::Update(std::span<const TargetCandidate> candidates,
                                             double time_seconds) {
  if (!initialised_) return std::nullopt;
  const bool gated = time_seconds - last_seen_seconds_ <= options_.gate_seconds;
  std::optional<size_t> best;
  double best_score = -1.0;
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (gated && (candidates[i].position - target_.position).norm() > options_.gate_meters) {
      continue;
    }
    const std::array<double, 4> bc = Similarity(target_.appearance, candidates[i].appearance);
    bool pass = true;
    for (size_t k = 0; k < 4; ++k) pass &= bc[k] >= options_.thresholds[k];
    const double score = (bc[0] + bc[1] + bc[2] + bc[3]) / 4.0;
    if (pass && score > best_score) {
      best_score = score;
      best = i;
    }
  }
  if (best) Initialise(candidates[*best], time_seconds);
  return best;
}

}  // namespace omnilrf::people

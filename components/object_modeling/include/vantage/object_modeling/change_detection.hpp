// Change detection against a background map (paper §7.3, [15]): per pixel of a depth frame, the
// probability that the scene changed there since the background was mapped.
//
// The background is the labeled mesh of a completed map (surface + frontier), rendered with
// Embree from the frame's pose. Per pixel with a valid depth z (range r along the ray) the
// background's first hit along the same ray is
//   - a surface at range r_b, with unit normal n: the ray crossed known free space up to it;
//   - a frontier triangle, or nothing: the background never saw there, so the pixel carries no
//     evidence (kUnknown), whatever it measures.
// The background map places a silhouette (a table's edge) up to a voxel off, and a ray past it
// then meets the floor in one and the table in the other. So the measurement is compared with
// the range [r_min, r_max] of the background's surface ranges over a window of pixels around the
// ray that spans silhouette_tolerance_voxels at the frame's median depth. The residual is
// d = r_min - r where the measurement lies in front of every one (d > 0), d = r_max - r where it
// lies behind every one (d < 0), and d = r_b - r in between (r_b: this pixel's background) when
// that is within same_sigmas * s; in between and farther from r_b, the ray passes a silhouette
// and the pixel carries no evidence (kUnknown). Three hypotheses explain d:
//   same     d ~ Normal(0, s^2), s^2 = sigma_z(z)^2 + sigma_z(z_b)^2 + (sigma_surface / c)^2,
//            c = max(|cos(ray, n)|, min_cos): the sensor's noise at both depths plus the
//            background surface's own position error, stretched along an oblique ray;
//   added    something new stands in front: d ~ Uniform(0, r_b - r_min);
//   removed  the background surface is gone and the ray ends behind it:
//            d ~ Uniform(-(r_max - r_b), 0);
// with priors prior_added, prior_removed and 1 - both. p_added and p_removed are the posteriors
// (Bayes' rule over the three). This is a probability, not a threshold: a residual of 3 s on a
// noisy far pixel counts for less than the same residual near by, and a grazing view of the
// background (c small) can hardly tell anything.
//
// Frames: T_W_C of the frame (optical: x right, y down, z forward), world W for the mesh.
// Thread safety: a ChangeDetector is used by one thread at a time (it renders and evaluates rows
// on the caller's TBB arena); the BackgroundModel it refers to is immutable and may be shared.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "vantage/common/camera.hpp"
#include "vantage/common/ray_caster.hpp"
#include "vantage/mapping/map_snapshot.hpp"
#include "vantage/mapping/mesh.hpp"

namespace vantage::object_modeling {

struct ChangeDetectionConfig {
  DepthNoiseModel noise;  // the camera's (common/camera.hpp)
  // The background surface's position error (m) along its normal: the zero crossing of a TSDF
  // interpolated between voxel centres. A fraction of the background's voxel size.
  double surface_sigma_voxels = 0.25;
  // Cosine below which an oblique view counts as this oblique (caps the stretch of the surface
  // error along the ray at 1 / min_cos).
  double min_cos = 0.1;
  double prior_added = 0.1;
  double prior_removed = 0.1;
  // Every stride-th pixel in u and v is evaluated (1 = all). 2 keeps a 2 cm voxel at 4 m covered
  // by at least one evaluated pixel of a 525 px focal length camera.
  int pixel_stride = 2;
  // The window of the silhouette test (see the file comment), in background voxels.
  double silhouette_tolerance_voxels = 1.0;
  double same_sigmas = 3.0;

  // Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

// A background map made renderable: its labeled mesh (frontier on the bounds too, so unseen wall
// strips read as unseen) in an Embree scene. Immutable after construction.
class BackgroundModel {
 public:
  explicit BackgroundModel(mapping::MapSnapshot map);
  const mapping::MapSnapshot& map() const { return map_; }
  const mapping::LabeledMesh& mesh() const { return mesh_; }
  const RayCaster& caster() const { return caster_; }
  double voxel_size_m() const { return map_.config().voxel_size_m; }

 private:
  mapping::MapSnapshot map_;
  mapping::LabeledMesh mesh_;
  RayCaster caster_;
};

enum class PixelChange : std::uint8_t {
  kNoReading = 0,  // the frame has no valid depth here
  kUnknown = 1,    // the background did not see along this ray: no evidence
  kEvidence = 2,   // p_added / p_removed hold the posteriors
};

// The evaluated pixels of one frame: a (width / stride) x (height / stride) image, pixel (i, j)
// standing for the frame's pixel (stride * i, stride * j).
struct ChangeImage {
  int stride = 1;
  int width = 0;
  int height = 0;
  std::vector<PixelChange> kind;
  std::vector<float> p_added;         // posterior of "something new in front"
  std::vector<float> p_removed;       // posterior of "the background surface is gone"
  std::vector<float> background_z_m;  // z-depth of the background surface, 0 where none
  std::vector<float> measured_z_m;    // the frame's z-depth, 0 where no reading
  std::vector<float> sigma_m;         // s of the "same" hypothesis (along the ray, m)
  std::size_t evidence_pixels = 0;
  std::size_t added_pixels = 0;    // p_added > 0.5
  std::size_t removed_pixels = 0;  // p_removed > 0.5
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * width + i; }
};

// The posteriors of the three hypotheses for one pixel (see the file comment): residual d (m,
// along the ray, > 0 in front), s (m), and the ray ranges available in front of and behind the
// background surface (m).
struct ChangePosterior {
  double p_added = 0.0;
  double p_removed = 0.0;
};
ChangePosterior change_posterior(double residual_m, double sigma_m, double range_in_front_m,
                                 double range_behind_m, double prior_added, double prior_removed);

class ChangeDetector {
 public:
  // Throws std::invalid_argument for a bad config.
  ChangeDetector(std::shared_ptr<const BackgroundModel> background, ChangeDetectionConfig config);

  // Evaluates a frame (its intrinsics' range limits apply). The returned image stays valid until
  // the next call.
  const ChangeImage& detect(const DepthFrame& frame);

  const ChangeDetectionConfig& config() const { return config_; }
  const BackgroundModel& background() const { return *background_; }

 private:
  std::shared_ptr<const BackgroundModel> background_;
  ChangeDetectionConfig config_;
  ImageHits hits_;
  ChangeImage image_;
  // Window extremes of the background, and scratch.
  std::vector<float> range_min_, range_max_, scratch_, scratch_hi_;
};

}  // namespace vantage::object_modeling

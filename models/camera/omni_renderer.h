// Ray-traced images of the hyperbolic-mirror camera (models/camera/hyperbolic_camera.h) in a
// world::Scene — the simulated counterpart of the thesis' 1024 × 768 omnidirectional images
// (§4.1, Figs. 4.3, 5.13, 5.14): floor, walls, doors and their frames (the vertical edges of
// §4.2.3), pillars, the gray floor board, walkers with clothing colours and skin-coloured heads
// (§4.3.3), the low-light darkening that the thesis remedies with histogram equalisation
// (§4.1.2) and seeded sensor noise. The truth (projection centre, mirror, rotation offset) is the
// HyperbolicCamera and OmniRig the image was rendered with.
//
// Every pixel between the camera's own reflection and the mirror rim is back-projected to a 3D
// ray from the single viewpoint; the ray walks the scene's outline crossings
// (world::Scene::TraceCrossings — the LRF's geometry, not a copy) and stops at the first element
// side whose [bottom, top] contains its height there, at the top (or bottom) face of a box or
// pillar it is above (below) when it reaches that face's height, at the floor, or at the
// ceiling. Walkers are their world::BodyParts (legs and arms swinging with the gait, torso,
// hands, head — the cylinders the LRF sees), traced after a bounding-circle test and kept when
// nearer than the scene: shoes dark, legs in the trousers' colour, torso and sleeves in the
// shirt's, hands and face in the walker's skin tone, hair on the top and the back of the head.
//
// Light. A scene without lamps keeps a fixed diffuse light (walls facing different ways get
// different shades; the near floor brightest). A scene with elements of material "lamp"
// (ceiling panels) is lit by them: each panel is a point source at its centre, just below the
// ceiling, whose output is seeded (`lighting_seed`: tubes age unevenly, some are off), and a
// surface gets ambient + Σ output · cos(incidence) / distance² (Lambert, inverse square), so
// the corridor has brighter and darker zones that move through the image as the robot drives.
// Surfaces are Lambertian; colours come from the element's material name (SurfaceColours()).
// Simplifications: glass is an opaque tinted surface (no view through it), there are no shadows
// or reflections, and the mirror has no blur.
//
// Deterministic for a fixed seed. Thread-safe (pure function of its inputs).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "models/camera/hyperbolic_camera.h"
#include "models/core/pose2.h"
#include "models/world/scene.h"
#include "models/world/walkers.h"

namespace omnilrf::camera {

// Blue, green, red in [0, 255] (OpenCV order), before darkening.
using Bgr = std::array<double, 3>;

// The colour of each built-in material (matte painted wall, wood doors, gray board, ...), also
// "floor", "ceiling", "skin" and "unknown" (materials not in the table).
const std::map<std::string, Bgr>& SurfaceColours();

// Where the camera sits: coaxial with the LRF (the thesis aligned both centres with a vernier
// caliper, §4.2.1) at the robot pose, rotated by the rig's rotation offset.
struct OmniRig {
  // Robot = LRF pose in the world.
  core::Pose2 pose;
  // Height of the mirror's single viewpoint above the floor (thesis: camera at 180 cm).
  double viewpoint_height_meters = 1.8;
  // LRF azimuth − camera azimuth of the same direction (thesis Table 5.6: 4.75°). A direction at
  // azimuth α in the LRF frame appears at image azimuth α − offset (image_ops.h convention).
  double rotation_offset_degrees = 4.75;

  // World direction of a mirror-frame direction, and back.
  Eigen::Vector3d MirrorToWorld(const Eigen::Vector3d& direction_mirror) const;
  Eigen::Vector3d WorldToMirror(const Eigen::Vector3d& vector_world) const;
  // Pixel of a world point (x, y, height above the floor); nullopt as HyperbolicCamera::Project.
  std::optional<Eigen::Vector2d> ProjectWorldPoint(const HyperbolicCamera& camera,
                                                   const Eigen::Vector3d& point_world) const;
};

struct OmniRenderOptions {
  // The walkers' instant (s).
  double time_seconds = 0.0;
  // Low-light darkening (§4.1.2, Fig. 4.3a): the mirror image reaches the sensor at this
  // fraction of the scene's brightness; the thesis' images use about a third of the 8-bit range.
  double exposure = 0.45;
  // Extra darkening towards the rim: brightness × (1 − vignetting (r / rim)²).
  double vignetting = 0.3;
  // Additive Gaussian sensor noise per channel (8-bit gray levels, 1σ).
  double noise_stddev = 2.0;
  std::uint64_t seed = 1;
  // Samples per pixel along each axis (1 = one ray through the pixel centre).
  int supersample = 1;
  // The corridors' ceiling (m above the floor); rays above every wall end there.
  double ceiling_height_meters = 3.0;
  // Rays end here (m along the horizontal): beyond, the image shows the far background.
  double max_range_meters = 80.0;
  // Clothing (shirt, trousers) of walker k when k < walker_clothing.size(); WalkerClothing(k)
  // otherwise. Lets a scenario dress two walkers alike.
  std::vector<std::pair<Bgr, Bgr>> walker_clothing;
  // Skin tone of walker k when k < walker_skin.size(); WalkerSkin(k) otherwise.
  std::vector<Bgr> walker_skin;
  // The lamps' outputs (scenes with "lamp" elements): fixed for a site, unlike `seed`, which a
  // sequence changes per frame.
  std::uint64_t lighting_seed = 1;
  // Relative 1σ spread of the lamps' outputs (aged fluorescent tubes differ by tens of %).
  double lamp_variation = 0.3;
  // Probability that a lamp is off (a dead tube): a dark zone of the corridor.
  double lamp_off_probability = 0.15;
  // Share of the light that reaches a surface indirectly (walls and ceiling re-emit it).
  double ambient_light = 0.35;
  // When not empty (8-bit, camera size): only pixels where it is non-zero are ray-traced; the
  // rest are left black (0). Noise is drawn for every pixel either way, so a traced pixel has
  // the value it has in the full image. For pipelines that look only at a few regions.
  cv::Mat render_mask;

  void Validate() const;
};

// Clothing colours of walker k (shirt, trousers): 16 shirts and 6 trousers, so the first 48
// walkers are dressed differently; the first 8 shirts are the thesis' (Figs. 5.36–5.40).
std::pair<Bgr, Bgr> WalkerClothing(size_t walker_index);

// A skin tone of the Monk Skin Tone Scale (Monk 2019; Google 2022: ten swatches from the
// lightest to the darkest skin), walker k taking MonkSkinTone(kWalkerSkinOrder[k % 10]): the
// first tones are the mid tones common at the thesis' site (Taiwan), then the others.
Bgr MonkSkinTone(int monk_index);  // 1..10; throws core::InvalidOptions otherwise
Bgr WalkerSkin(size_t walker_index);
// Hair colour of walker k (black, dark brown, brown, gray, blond, ...).
Bgr WalkerHair(size_t walker_index);

// Renders a BGR 8-bit image of camera.width_px × camera.height_px. Throws core::InvalidOptions
// for broken options or camera.
cv::Mat RenderOmniImage(const world::Scene& scene, std::span<const world::Walker> walkers,
                        const HyperbolicCamera& camera, const OmniRig& rig,
                        const OmniRenderOptions& options = {});

// The gray floor board of the projection-centre search (thesis §5.2.2 II, Figs. 5.12, 5.13): a
// round gray board 1 cm high of `radius_meters` centred at `centre` (under the rig), whose outline
// images to a circle about the projection centre. Named "gray-board-round".
void AddRoundFloorBoard(world::Scene* scene, const Eigen::Vector2d& centre,
                        double radius_meters = 1.1);

// `count` walkers standing at seeded spots 1.5–6 m from `position` with free space around them
// (checked with the scene's LRF ray at 0.9 m), each walking 1 m from there at 1 m/s from t = 0.
std::vector<world::Walker> PlaceWalkers(const world::Scene& scene, const Eigen::Vector2d& position,
                                        int count, std::uint64_t seed);

// A side photograph of the bare mirror (thesis Fig. 4.22a, 5.32a: the profile the SVD conic fit
// reads): the hyperboloid's silhouette, Z from the apex b to `height_mm` above the centre, seen
// orthographically at `px_per_mm` with the mirror axis vertical (image up = +Z), bright
// mirror on a dark background, supersampled 4 × 4. The mirror centre (Z = 0 on the axis) is at
// pixel `centre_px`. Returns an 8-bit gray image.
cv::Mat RenderMirrorProfile(const HyperbolicCamera& camera, double height_mm, double px_per_mm,
                            const cv::Size& size, const Eigen::Vector2d& centre_px);

}  // namespace omnilrf::camera

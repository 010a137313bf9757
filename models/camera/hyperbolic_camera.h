// Single-viewpoint hyperbolic-mirror (catadioptric) camera: a pinhole camera looking up into a
// convex hyperboloidal mirror whose outer focus is the pinhole (Baker & Nayar 1999; Yamazawa,
// Yagi & Yachida's HyperOmni Vision, Yagi et al. 2005; thesis §4.1.1 Fig. 4.1, §4.3.2
// Fig. 4.24, Eq. 4.7–4.13, §5.5.1 Eq. 5.7).
//
// Geometry (mirror frame, Z up, origin at the hyperboloid's centre): the mirror is the upper
// sheet of  Z²/b² − (X² + Y²)/a² = 1,  c = √(a² + b²); its foci are F = (0, 0, c) (the single
// viewpoint, behind the mirror) and F' = (0, 0, −c) (the camera's pinhole). A ray from a world
// point P towards F meets the mirror at M and is reflected through F' — the focal property of the
// hyperbola — so every pixel sees along one line through F.
//
//  Project (P relative to F, unit direction v = (v_x, v_y, v_z)): M = F + λ v with
//    (c + λ v_z)²/b² − λ² (v_x² + v_y²)/a² = 1  ⇔  λ² (v_z² − ρ² b²/a²) + 2 c v_z λ + a² = 0
//    (ρ² = v_x² + v_y² = 1 − v_z²); the discriminant is b²(v_z² + ρ²) = b², and the root on
//    the mirror side is  λ = a² / (b − c v_z)  (v_z = −1 gives the apex, λ = c − b). It exists
//    while v_z < b/c, the asymptote: directions steeper upwards never meet the mirror.
//    The pinhole at F' looking up (+Z) with focal length f maps M to
//    u = u0 + f M_X / (M_Z + c),  v = v0 + f M_Y / (M_Z + c).
//  BackProject: the pinhole ray F' + s (x, y, 1), x = (u − u0)/f, y = (v − v0)/f, r² = x² + y²,
//    meets the upper sheet at  s = a² / (c − b √(1 + r²))  (r = 0 gives the apex Z = b); it
//    exists while r < a/b. The viewing direction is M − F.
//  Horizon (the thesis' HPVCL, "horizontal passing through the virtual centre line"): v_z = 0
//    gives λ = a²/b, M = (a²/b, c), radius f a² / (2 b c) in the image — every point at the
//    viewpoint's height lies on this circle (thesis Pixel_Radius = 308 px, §5.2.2 II).
//
// Image axes: u right, v down; the mirror frame's X is +u and Y is +v, so (X, Y, Z) is
// right-handed with Z up and an azimuth atan2(Y, X) — counter-clockwise seen from above — is the
// image azimuth from +u towards +v (models/camera/image_ops.h). The rig yaw (rotation offset to
// the LRF) is applied by the caller (OmniRig in omni_renderer.h).
//
// Thesis discrepancies (each checked against the derivation above):
//  - Eq. 5.7 writes y²/a² − x²/b² = 1 (a the vertical semi-axis) but Eq. 4.9 solves the line
//    against z²/b² − d²/a² = 1 (b vertical: the (b/a)² and z1² − b² terms); the two equations
//    swap a and b. Here b is vertical (Yagi's convention, Eq. 4.9).
//  - Eq. 4.8 prints d_c = √(a² / (−1 + (c/b)²)), which is b; the mirror radius at the focus height
//    z = c is a √((c/b)² − 1) = a²/b. Only the latter makes Eq. 4.11 (d_0 = 0.25 d_c) the
//    horizon radius of Eq. 4.13 (d_p at M = (a²/b, c) is a² c / (4 b c) = 0.25 a²/b).
//  - Eq. 4.7 divides by d_1 where the slope of the line from (d_2, z_2) through the focus needs
//    d_2: dis = (z_2 − z_1)/d_2 with z_1 = c.
//  - Eq. 4.12–4.13 put the image plane at z = −c/2 (a focal length of c/2 in mirror units); the
//    pixel scale then comes from the HPVCL radius. Here f is in pixels directly.
//
// Value type; const methods are thread-safe.
#pragma once

#include <Eigen/Core>
#include <optional>

namespace omnilrf::camera {

struct HyperbolicCamera {
  // Mirror semi-axes (mm): thesis §5.5.1 (a = 0.81 cm, b = 0.79 cm, c = 1.13 cm; c = √(a² + b²)
  // holds for the printed values to their 2 decimals).
  double a_mm = 8.1;  // radial
  double b_mm = 7.9;  // vertical (along the mirror axis)
  // Pinhole focal length (px). 839 px puts the horizon circle at the thesis' 308 px
  // (f = 308 · 2bc/a²) and Table 5.5's 60 cm suitcase at 190–273 px over 2.5–10.5 m (thesis
  // 208–272 px).
  double focal_length_px = 839.0;
  // Projection centre = principal point (px): thesis Table 5.4 (530, 394).
  Eigen::Vector2d centre_px{530.0, 394.0};
  // The mirror's outer rim and the camera's own reflection (px from the centre): the annulus
  // between them shows the world (thesis Figs. 5.13, 5.14; the rim at 380 px is ~11° above the
  // horizon with the default mirror).
  double rim_radius_px = 380.0;
  double inner_radius_px = 60.0;
  int width_px = 1024;
  int height_px = 768;

  double c_mm() const;
  // Throws core::InvalidOptions naming the field (non-positive axes, focal length or size, an
  // inner radius not below the rim, a rim beyond the asymptote radius f a/b).
  void Validate() const;

  // Pixel of a point given relative to the single viewpoint F in the mirror frame (any length
  // unit); nullopt at F itself or above the asymptote (v_z >= b/c). No rim check.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& point_from_viewpoint) const;
  // Unit viewing direction (from F, mirror frame) of a pixel; nullopt beyond the asymptote
  // radius f a/b. No rim check.
  std::optional<Eigen::Vector3d> BackProject(const Eigen::Vector2d& pixel) const;
  // Radius (px) at which directions of elevation `elevation_radians` (above the horizontal)
  // appear; nullopt above the asymptote.
  std::optional<double> RadiusAtElevationPx(double elevation_radians) const;
  // The HPVCL circle: f a² / (2 b c).
  double HorizonRadiusPx() const;
  // True inside the annulus inner_radius_px <= r <= rim_radius_px.
  bool SeesWorld(const Eigen::Vector2d& pixel) const;
};

}  // namespace omnilrf::camera

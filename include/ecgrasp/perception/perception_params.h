#pragma once

#include <string>

namespace ecgrasp::perception {

/// Parameters of the perception pipeline. Pixel sizes are given for a 640-pixel-wide image
/// and scaled with the image width (a QVGA frame uses half of each).
struct PerceptionParams {
  /// kOrganized: ecgrasp's own integral-image normals and region growing on the organized
  /// grid (the default: the same quantities as PCL's, several times faster). kPcl:
  /// pcl::IntegralImageNormalEstimation (covariance) and pcl::RegionGrowing, kept as the
  /// reference the organized backend is tested against.
  enum class Backend { kOrganized, kPcl };
  Backend backend = Backend::kOrganized;
  /// Invalid runs at most this long (in a row or a column) between two valid pixels of
  /// similar depth are filled by linear interpolation before normals [px at VGA].
  int hole_fill_max_px_vga = 4;
  /// Integral-image normal smoothing window [px at VGA].
  double normal_smoothing_px_vga = 20.0;
  /// A second, finer pass [px at VGA; 0: none]: normals with this window and region growing
  /// over the pixels no segment took, for faces narrower than the main window (whose normals it
  /// blurs across both of their creases): a shelf board's front, a box side between occluders.
  /// Windows are applied as a radius of half the window, rounded (at QVGA 5 and 3 px). Its
  /// segments need min_small_segment_px (those below min_segment_px form convex creases only,
  /// see there) and min_segment_width scaled by the ratio of the windows as given; they form no
  /// one-segment boundary edges, and creases among themselves only
  /// where their normals are at least fine_crease_min_bend_deg apart [deg] (the corner of a box
  /// smaller than two main windows): the fine window cuts a curved surface into strips that would
  /// give both.
  double fine_normal_smoothing_px_vga = 10.0;
  /// Smallest angle between the normals of two fine-pass segments that form a crease [deg]
  /// (see above; 0: any two do, 180: none do).
  double fine_crease_min_bend_deg = 60.0;
  /// Depth change between neighbours that counts as a discontinuity, relative to depth
  /// (normals, region growing and PCL's organized edges all use it).
  double depth_discontinuity_factor = 0.02;
  /// Region growing: largest angle between a pixel's normal and its segment seed's normal
  /// [deg], and largest surface curvature λ0/(λ0+λ1+λ2) of a pixel that may seed or extend a
  /// segment.
  double smoothness_deg = 12.0;
  double curvature_threshold = 0.15;
  /// Smallest planar segment [px at VGA] and the largest RMS distance of its pixels from its
  /// fitted plane [m] at 1 m depth (scaled with depth squared, as sensor noise is). Small enough
  /// for the part of a 10 cm box face seen between occluders in clutter (600 dropped some).
  int min_segment_px_vga = 300;
  /// Smallest fine-pass segment [px at VGA]: a small box's top. A fine-pass segment smaller
  /// than min_segment_px joins the segments after the creases between the others are found,
  /// and forms only convex creases: earlier, it would take the votes between the larger faces
  /// around it, and the concave creases it forms are mostly a box a few millimetres off a wall,
  /// closer than the sensor resolves. At min_segment_px_vga or above: no such segments.
  int min_small_segment_px_vga = 150;
  /// Segments narrower than this in their thinnest in-plane direction (2σ of their pixels,
  /// expressed in pixels at their depth) are the blurred band of a crease, not a surface.
  double min_segment_width_px_vga = 12.0;
  /// Region growing (organized backend): largest distance of a pixel from its seed's tangent
  /// plane [m] at 1 m depth, scaled with depth squared.
  double max_seed_plane_distance_at_1m_m = 0.03;
  double max_plane_rms_at_1m_m = 0.012;
  /// Creases between two segments: pixels of both within this image distance of each other
  /// [px at VGA] whose planes meet between them, every measured pixel in between within
  /// crease_depth_tolerance of the depth of the plane on its side [m at 1 m, scaled with depth
  /// squared, as sensor noise is], and at least min_crease_px such pairs along at least
  /// min_edge_length. A 10 cm crease 2 m away is about 14 px long at QVGA: a higher vote count
  /// misses the short creases of cluttered scenes.
  int crease_band_px_vga = 32;
  double crease_depth_tolerance_at_1m_m = 0.008;
  int min_crease_px_vga = 16;
  /// A concave crease run is dropped when, within 4 px at VGA of its image segment, more of its
  /// segments' pixel pairs (those with no pixel between them missing) failed on a measured
  /// pixel that is on neither plane on that plane's side of the crossing than this many per
  /// vote it has: the faces stand apart by a gap of about a pixel (a box 2.5–4 cm off a wall at
  /// QVGA, its side seen at a grazing angle) and the wall shows through the gap on the box's
  /// side of the planes' line. A large value (1e9) keeps every run.
  double crease_max_jumps_per_vote = 0.2;
  /// Votes a one-segment boundary edge needs, and a rejected (shadow or depth-jump) crease
  /// candidate to be reported [px at VGA].
  int min_boundary_px_vga = 40;
  double min_edge_length_m = 0.05;
  /// An edge whose votes leave a gap longer than this [px at VGA, at the edge's depth] is
  /// split there (an edge seen on both sides of an occluder is two edges).
  double max_edge_gap_px_vga = 20.0;
  /// One-segment boundary edges: a boundary pixel votes convex when, within the crease band
  /// beyond it, the surface continues more than this far behind the segment's plane [m at 1 m,
  /// scaled with depth squared beyond 1 m], the depth jumps between neighbours, or a pixel
  /// still on the plane is the near side of a depth jump (PCL's occluding label) with a
  /// surface behind the plane beyond it. Straight runs are found by RANSAC with this inlier
  /// distance [m at 1 m, scaled as above] and need min_boundary_px votes.
  double boundary_behind_plane_at_1m_m = 0.01;
  double boundary_line_tolerance_at_1m_m = 0.008;

  /// Whether every parameter is in range (positive sizes and tolerances, the fine window
  /// narrower than the main one); *error says which is not.
  bool IsValid(std::string* error = nullptr) const;
};

}  // namespace ecgrasp::perception

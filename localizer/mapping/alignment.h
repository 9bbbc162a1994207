#pragma once

#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "localizer/dataset/landmark_passes.h"
#include "localizer/geo/control_points.h"
#include "localizer/geo/geodesy.h"
#include "localizer/geometry/rigid3.h"
#include "localizer/geometry/similarity.h"
#include "localizer/geometry/tum.h"

namespace vl {

// `--align` of vl-build: survey-gt | none | control:FILE | gps[:FILE] |
// distance:A,B,METRES. gps without a file is the dataset's survey track.
struct AlignSpec {
  enum class Method { kNone, kSurveyGt, kControl, kGps, kDistance };
  Method method = Method::kSurveyGt;
  std::filesystem::path file;  // For control: and gps: (empty: the dataset's).
  // distance: the ids of two landmarks of the manifest and the taped
  // distance between the points where the survey passed them (metres).
  std::string landmark_a, landmark_b;
  double distance_m = 0.0;

  // Throws UsageError for anything else, and for a distance between one
  // landmark and itself or one that is not a positive number.
  static AlignSpec Parse(const std::string& text);
  // "none", "survey-gt", "control", "gps", "distance".
  std::string Name() const;
};

// `--orient` of vl-build, for distance alignment: none (the scaled model
// keeps the mapper's axes and origin) | gps[:FILE] (rotation and translation
// fitted to the GPS track, the scale kept from the distance).
struct OrientSpec {
  bool gps = false;
  std::filesystem::path file;  // For gps: (empty: the dataset's track).

  // "" or "none", gps or gps:FILE; throws UsageError for anything else.
  static OrientSpec Parse(const std::string& text);
};

// `--gps-offset` of vl-build: how the GPS track's clock is put on the
// video's. The offset is the seconds the video started after the track's
// first fix.
struct GpsOffsetSpec {
  enum class Mode {
    kDefault,   // The video's creation time, else the first fix.
    kGiven,     // offset_s.
    kEstimate,  // Searched by the alignment, from the default.
  };
  Mode mode = Mode::kDefault;
  double offset_s = 0.0;  // kGiven: seconds.

  // "" (default), "auto" (estimate) or a number of seconds; throws
  // UsageError for anything else.
  static GpsOffsetSpec Parse(const std::string& text);
};

struct AlignmentOptions {
  // A reference pose is used for a frame if one lies within this of the
  // frame's time (seconds); between two such poses it is interpolated.
  double max_time_gap_s = 0.2;
  // GPS fits are robust (Huber) at this scale: consumer GPS errs by metres.
  double gps_huber_m = 3.0;
  // GPS fixes come about once a second: a frame's position is interpolated
  // between fixes up to this far from its time (seconds).
  double gps_max_time_gap_s = 1.5;
  // --gps-offset auto searches the default offset +- this range, first in
  // coarse and then in fine steps around the best (seconds).
  double gps_offset_range_s = 30.0;
  double gps_offset_coarse_s = 0.25;
  double gps_offset_fine_s = 0.01;
  // An estimated offset whose standard error is above this is refused
  // (seconds): a walk that hardly turns or changes speed does not fix it,
  // and at walking speed each second of error moves the model 1.4 m along
  // the walk.
  double gps_offset_max_sigma_s = 1.0;
  // distance: a landmark's model position is the mapped camera centre at its
  // pass, interpolated between mapped frames (extrapolated beyond the first
  // or last) if the nearest is at most this far from it (seconds).
  double landmark_max_time_gap_s = 1.0;
  // distance: the landmarks' model positions must be at least this far
  // apart, relative to the mapped centres' extent (unitless).
  double min_landmark_separation = 1e-3;
  // GPS fits take their vertical partly from the cameras (LevelWithCameras):
  // the cameras' mean up axis is vertical to within camera_tilt_deg, degrees
  // (an upright phone or vehicle camera's usual tilt; 0 keeps the track's
  // own vertical, as for a camera that looks down), and the track's altitude
  // errs by gps_vertical_sigma_m with errors that persist for
  // gps_error_correlation_s (consumer GPS).
  double camera_tilt_deg = 5.0;
  // GPS fits hold each camera's up axis to the world's by its tip at this
  // lever (metres; AlignCentresUpright): enough to fix a straight walk's
  // roll, small beside metre-level GPS residuals elsewhere. 0: not held.
  double gps_up_lever_m = 1.0;
  double gps_vertical_sigma_m = 5.0;
  double gps_error_correlation_s = 20.0;
  Sim3Options sim3;  // For survey-gt and control points.

  void Check() const;
};

// A mapped camera: its time in the survey, its centre and its orientation in
// the model frame.
struct TimedCentre {
  int frame_index = 0;
  double t = 0.0;  // Seconds from the survey start.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Quaterniond model_from_cam = Eigen::Quaterniond::Identity();
};

struct AlignmentResult {
  bool ok = false;
  std::string method;   // As AlignSpec::Name().
  std::string message;  // Why it failed; empty when ok.
  // The file the fit was made to (ground truth, control points, GPX or
  // landmark passes), which a failure is reported against; filled by the
  // build stage that read it, empty when there is none.
  std::filesystem::path source_file;
  Sim3d world_from_model;           // Identity unless ok.
  int points_used = 0;              // Correspondences in the fit.
  std::vector<double> residuals_m;  // Per correspondence, metres.
  double rms_m = 0.0;               // Metres.
  std::vector<int> frames_used;     // Frame indices (camera-centre fits).
  // gps: seconds the video started after the track's first fix, and where
  // that came from: "first-fix", "creation-time", "flag" or "estimated".
  double gps_offset_s = 0.0;
  std::string gps_offset_from;
  // gps: the estimated offset's standard error, seconds (0 when not
  // estimated).
  double gps_offset_sigma_s = 0.0;
  // gps, estimated: the fit residuals' correlation from fix to fix, which
  // widened the standard error (GpsOffsetEstimate::fix_correlation).
  double gps_fix_correlation = 0.0;
  // distance: the landmarks' distance in the model frame (model units) and
  // the taped one (metres); orientation "none" or "gps".
  double model_distance = 0.0;
  double taped_distance_m = 0.0;
  std::string orientation;
  // gps: how far LevelWithCameras tilted the track's vertical toward the
  // cameras', degrees.
  double levelled_deg = 0.0;
};

// Position of `reference` at time t, interpolated between the bracketing
// poses if both lie within max_gap_s, else the nearest within max_gap_s.
// With `extrapolate` (a dense track, such as the mapped centres), any t with
// a pose within max_gap_s is interpolated between its bracketing poses, or
// beyond the first or last pose extrapolated along the two nearest.
std::optional<Eigen::Vector3d> PositionAt(const Trajectory& reference, double t,
                                          double max_gap_s,
                                          bool extrapolate = false);

// Sim3 fit of mapped camera centres to reference positions at the same times
// (survey ground truth, or GPS in ENU). Fails (a status) with < 3 usable
// frames or collinear centres.
//
// When the reference carries orientations (survey ground truth), they are
// fitted too: a survey along a straight street has nearly collinear centres,
// whose roll about the street axis the centres alone barely fix (it showed as
// a steady 10 degree rotation error and decimetres of lateral error). Each
// camera then adds the tips of its axes at `orientation_lever_m` (world
// metres) to the fit, so one degree of misalignment costs as much as
// orientation_lever_m * 1.7 cm of position. Residuals and rms are of the
// centres only.
AlignmentResult AlignCentres(const std::vector<TimedCentre>& centres,
                             const Trajectory& reference,
                             const Sim3Options& sim3, double max_time_gap_s,
                             const std::string& method,
                             double orientation_lever_m = 1.0);

// As AlignCentres for a position-only reference (GPS), each camera's up axis
// (its -y) also held to the world's up (+z) by its tip at up_lever_m (world
// metres). A straight walk's centres leave the roll about their line free,
// and GPS has no orientation to fix it; upright cameras do. Cameras that
// disagree on up (the mean of their up axes shorter than 0.5) add nothing.
AlignmentResult AlignCentresUpright(const std::vector<TimedCentre>& centres,
                                    const Trajectory& reference,
                                    const Sim3Options& sim3,
                                    double max_time_gap_s,
                                    const std::string& method,
                                    double up_lever_m);

// Pose of `reference` at time t (slerp between the bracketing poses), under
// the same rules as PositionAt. nullopt for position-only references.
std::optional<Rigid3d> PoseAt(const Trajectory& reference, double t,
                              double max_gap_s);

// Scale from a taped distance: the model positions of the landmarks
// spec.landmark_a and spec.landmark_b put spec.distance_m apart. A
// landmark's model position is the mapped centre at its pass, if a mapped
// frame lies within options.landmark_max_time_gap_s of it: interpolated
// linearly in time between the centres that bracket the pass, or
// extrapolated at the velocity of the two nearest before the first or after
// the last mapped frame. world_from_model is that scale alone. Fails (a status)
// when a landmark is not among `passes`, is passed where no mapped frame is
// near, or the two positions (nearly) coincide.
AlignmentResult AlignDistance(const std::vector<TimedCentre>& centres,
                              const std::vector<LandmarkPass>& passes,
                              const AlignSpec& spec,
                              const AlignmentOptions& options);

// Fit of control points' model xyz to their WGS84 positions in ENU about
// `origin` (as vl-annotate align does).
AlignmentResult AlignControlPoints(const std::vector<ControlPoint>& points,
                                   const GeoPoint& origin,
                                   const Sim3Options& sim3);

// A GPX track as a position trajectory in ENU about `origin`, with times
// relative to the first fix (= the video start, unless time_offset_s says the
// video started that many seconds after the first fix).
Trajectory GpsTrajectory(const GpxTrack& track, const GeoPoint& origin,
                         double time_offset_s = 0.0);

// A fit of the mapped centres to GPS fixes (`gps`, on the video's clock)
// with its tilt re-weighed between the track's and the cameras'. Consumer
// GPS altitude cannot fix the tilt of a walk of tens of metres (a straight
// one's roll not at all), while the cameras' mean up axis is vertical to
// within their tilt. Each tilt's uncertainty weighs it: the track's is its
// altitude error over the centres' horizontal spread along each direction,
// with as many independent fixes as error correlation times fit in the
// walk; the cameras' is options.camera_tilt_deg. The rotation is about the
// centres' centroid; residuals and RMS are recomputed. Returns `fit`
// unchanged when it failed, the cameras disagree on where up is (the mean of
// their up axes shorter than 0.5), or camera_tilt_deg is 0.
AlignmentResult LevelWithCameras(AlignmentResult fit,
                                 const std::vector<TimedCentre>& centres,
                                 const Trajectory& gps,
                                 const AlignmentOptions& options);

// A GPS clock offset found by EstimateGpsOffset.
struct GpsOffsetEstimate {
  double offset_s = 0.0;  // Seconds the video started after the first fix.
  // Its standard error from the fit's curvature in the offset and its
  // residuals, seconds; infinite when the fixes do not fix the offset.
  double sigma_s = 0.0;
  int fixes = 0;  // GPS fixes paired with mapped frames in the fine search.
  // Lag-one correlation of the fit's residuals from fix to fix (consumer
  // GPS drifts), by which sigma_s was widened over independent fixes'.
  double fix_correlation = 0.0;
  // An offset well away from offset_s (beyond 4 sigma) that fits the fixes
  // nearly as well (seconds), or NaN: the offset is then ambiguous.
  double rival_s = std::numeric_limits<double>::quiet_NaN();
};

// The GPS clock offset within start_s +- options.gps_offset_range_s whose
// robust fit of the track's fixes to the mapped centres has the least RMS,
// among the offsets that pair at least 90% of the most fixes any offset
// pairs (whether or not its fit succeeds: a straight walk's fit fails at
// every offset that pairs most of it, and a fit of a short stretch must not
// stand in for it). Each fix is paired with the centre interpolated at its
// time. Searched in coarse steps, then in fine steps about the best, where
// a parabola through the sum of squares gives the offset and its standard
// error. The fit can only single out an offset when the walk turns or
// changes speed; the standard error says how well it did. nullopt when no
// offset gives a fit, with the reason in *why (the failure of the fit
// pairing the most fixes) if given.
std::optional<GpsOffsetEstimate> EstimateGpsOffset(
    const std::vector<TimedCentre>& centres, const GpxTrack& track,
    const GeoPoint& origin, double start_s, const Sim3Options& sim3,
    const AlignmentOptions& options, std::string* why = nullptr);

}  // namespace vl

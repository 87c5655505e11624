#include "util/descriptors.hpp"

#include <map>

#include "robicp/error.hpp"

namespace robicp {

namespace {
// libpointmatcher's descriptor names and the filters that write them.
const std::map<std::string, std::string>& producers() {
  static const std::map<std::string, std::string> table = {
      {"normals", "SurfaceNormalDataPointsFilter (keepNormals: 1) or SamplingSurfaceNormalDataPointsFilter"},
      {"densities", "SurfaceNormalDataPointsFilter (keepDensities: 1) or SamplingSurfaceNormalDataPointsFilter "
                    "(keepDensities: 1)"},
      {"eigValues", "SurfaceNormalDataPointsFilter (keepEigenValues: 1), SamplingSurfaceNormalDataPointsFilter "
                    "(keepEigenValues: 1) or ElipsoidsDataPointsFilter"},
      {"eigVectors", "SurfaceNormalDataPointsFilter (keepEigenVectors: 1), SamplingSurfaceNormalDataPointsFilter "
                     "(keepEigenVectors: 1) or ElipsoidsDataPointsFilter"},
      {"matchedIds", "SurfaceNormalDataPointsFilter (keepMatchedIds: 1)"},
      {"meanDists", "SurfaceNormalDataPointsFilter (keepMeanDist: 1)"},
      {"observationDirections", "ObservationDirectionDataPointsFilter"},
      {"simpleSensorNoise", "SimpleSensorNoiseDataPointsFilter"},
      {"incidenceAngles", "IncidenceAngleDataPointsFilter (it needs normals and observationDirections)"},
      {"sphericality", "SphericalityDataPointsFilter"},
      {"saliency", "SaliencyDataPointsFilter or SpectralDecompositionDataPointsFilter"},
      {"labels", "SaliencyDataPointsFilter or SpectralDecompositionDataPointsFilter"},
      {"covariance", "ElipsoidsDataPointsFilter (keepCovariances: 1)"},
      {"weights", "ElipsoidsDataPointsFilter (keepWeights: 1)"},
      {"gestaltMeans", "GestaltDataPointsFilter (keepMeans: 1)"},
  };
  return table;
}
}  // namespace

std::string descriptor_producers(const std::string& name) {
  const auto it = producers().find(name);
  return it == producers().end() ? std::string() : it->second;
}

const Matrix3Xf& require_normals(const PointCloud& cloud, const std::string& user) {
  if (cloud.has_normals() || cloud.empty()) return cloud.normals;
  throw Error(user + " needs normals; add " + descriptor_producers("normals") + " before it");
}

const Eigen::MatrixXf& require_descriptor(const PointCloud& cloud, const std::string& name, const std::string& user,
                                          Index rows) {
  if (!cloud.has(name)) {
    const std::string made_by = descriptor_producers(name);
    throw Error(user + " needs the descriptor '" + name + "'" +
                (made_by.empty() ? ", which no data filter computes; give it in the cloud's file or add " +
                                       ("AddDescriptorDataPointsFilter (descriptorName: " + name + ") before it")
                                 : "; add " + made_by + " before it"));
  }
  const Eigen::MatrixXf& d = cloud.descriptor(name);
  if (rows >= 0 && d.rows() != rows)
    throw Error(user + ": the descriptor '" + name + "' has " + std::to_string(d.rows()) + " rows, " +
                std::to_string(rows) + " expected");
  return d;
}

}  // namespace robicp

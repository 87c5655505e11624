#include "util/descriptors.hpp"

#include <map>

#include "robicp/error.hpp"

namespace robicp {

namespace {
// libpointmatcher's descriptor names and the filters that write them.
const std::map<std::string, std::string>& producers() {
  static const std::map<std::string, std::string> table = {
      {"normals", "SurfaceNormalDataPointsFilter (keepNormals: 1), SamplingSurfaceNormalDataPointsFilter, "
                  "ElipsoidsDataPointsFilter, GestaltDataPointsFilter, SaliencyDataPointsFilter or "
                  "SpectralDecompositionDataPointsFilter"},
      {"densities", "SurfaceNormalDataPointsFilter (keepDensities: 1) or SamplingSurfaceNormalDataPointsFilter "
                    "(keepDensities: 1) or ElipsoidsDataPointsFilter (keepDensities: 1)"},
      {"eigValues", "SurfaceNormalDataPointsFilter (keepEigenValues: 1), SamplingSurfaceNormalDataPointsFilter "
                    "(keepEigenValues: 1) or ElipsoidsDataPointsFilter (keepEigenValues: 1)"},
      {"eigVectors", "SurfaceNormalDataPointsFilter (keepEigenVectors: 1), SamplingSurfaceNormalDataPointsFilter "
                     "(keepEigenVectors: 1) or ElipsoidsDataPointsFilter (keepEigenVectors: 1)"},
      {"matchedIds", "SurfaceNormalDataPointsFilter (keepMatchedIds: 1)"},
      {"meanDists", "SurfaceNormalDataPointsFilter (keepMeanDist: 1)"},
      {"observationDirections", "ObservationDirectionDataPointsFilter"},
      {"simpleSensorNoise", "SimpleSensorNoiseDataPointsFilter"},
      {"incidenceAngles", "IncidenceAngleDataPointsFilter (it needs normals and observationDirections)"},
      {"sphericality", "SphericalityDataPointsFilter"},
      {"unstructureness", "SphericalityDataPointsFilter (keepUnstructureness: 1)"},
      {"structureness", "SphericalityDataPointsFilter (keepStructureness: 1)"},
      {"surfaceness", "SaliencyDataPointsFilter or SpectralDecompositionDataPointsFilter"},
      {"curveness", "SaliencyDataPointsFilter or SpectralDecompositionDataPointsFilter"},
      {"pointness", "SaliencyDataPointsFilter or SpectralDecompositionDataPointsFilter"},
      {"tangents", "SaliencyDataPointsFilter (keepNormals: 1) or SpectralDecompositionDataPointsFilter (keepNormals: 1)"},
      {"labels", "SaliencyDataPointsFilter (keepLabels: 1) or SpectralDecompositionDataPointsFilter (keepLabels: 1)"},
      {"sticks", "SaliencyDataPointsFilter (keepTensors: 1) or SpectralDecompositionDataPointsFilter (keepTensors: 1)"},
      {"plates", "SaliencyDataPointsFilter (keepTensors: 1) or SpectralDecompositionDataPointsFilter (keepTensors: 1)"},
      {"balls", "SaliencyDataPointsFilter (keepTensors: 1) or SpectralDecompositionDataPointsFilter (keepTensors: 1)"},
      {"lambda1", "SpectralDecompositionDataPointsFilter (keepLambdas: 1)"},
      {"lambda2", "SpectralDecompositionDataPointsFilter (keepLambdas: 1)"},
      {"lambda3", "SpectralDecompositionDataPointsFilter (keepLambdas: 1)"},
      {"covariance", "ElipsoidsDataPointsFilter (keepCovariances: 1) or GestaltDataPointsFilter (keepCovariances: 1)"},
      {"weights", "ElipsoidsDataPointsFilter (keepWeights: 1)"},
      {"means", "ElipsoidsDataPointsFilter (keepMeans: 1) or GestaltDataPointsFilter (keepMeans: 1)"},
      {"shapes", "ElipsoidsDataPointsFilter (keepShapes: 1)"},
      {"pointIds", "ElipsoidsDataPointsFilter (keepIndices: 1)"},
      {"numOfNN", "ElipsoidsDataPointsFilter (keepIndices: 1)"},
      {"gestaltMeans", "GestaltDataPointsFilter (keepGestaltFeatures: 1)"},
      {"gestaltVariances", "GestaltDataPointsFilter (keepGestaltFeatures: 1)"},
      {"gestaltShapes", "GestaltDataPointsFilter (keepGestaltFeatures: 1)"},
      {"warpedXYZ", "GestaltDataPointsFilter (keepGestaltFeatures: 1)"},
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

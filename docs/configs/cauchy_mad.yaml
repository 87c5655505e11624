# The default pipeline (Babin et al. 2019, Table II) with Cauchy MAD.
readingDataPointsFilters:
  - SurfaceNormalDataPointsFilter: {knn: 20, keepNormals: 0, keepDensities: 1}
  - MaxDensityDataPointsFilter: {maxDensity: 10000}
  - RandomSamplingDataPointsFilter: {prob: 0.75}
referenceDataPointsFilters:
  - SurfaceNormalDataPointsFilter: {knn: 20, keepNormals: 1, keepDensities: 1}
  - MaxDensityDataPointsFilter: {maxDensity: 10000}
matcher:
  KDTreeMatcher: {knn: 3}
outlierFilters:
  - RobustOutlierFilter: {robustFct: cauchy, tuning: 0.8, scaleEstimator: mad}
errorMinimizer: PointToPlaneErrorMinimizer
transformationCheckers:
  - DifferentialTransformationChecker: {minDiffRotErr: 0.001, minDiffTransErr: 0.001, smoothLength: 3}
  - CounterTransformationChecker: {maxIterationCount: 40}

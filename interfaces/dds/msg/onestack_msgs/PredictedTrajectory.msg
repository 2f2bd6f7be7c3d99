float64 probability
PredictedPoint[] points

constant_velocity_prediction: {horizon: 5.0, step: 0.25}

# One point of a Curvepoints trajectory (world frame).
float64 x
float64 y
float64 heading        # rad
float64 curvature      # 1/m, positive to the left
float64 velocity       # m/s
float64 acceleration   # m/s^2

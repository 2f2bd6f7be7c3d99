# WGS84 geodetic point (degrees, metres): the origin of the world frame.
float64 latitude
float64 longitude
float64 altitude

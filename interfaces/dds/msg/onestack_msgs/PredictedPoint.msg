float64 t              # s after the object list's stamp
float64 x
float64 y
float64 heading
float64 velocity

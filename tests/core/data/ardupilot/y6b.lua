-- Written in the form of ArduPilot's Y6B frame: three arms with a coaxial pair each, the top
-- motor of every pair listed first; top motors CW, bottom motors CCW.
MotorsMatrix:add_motor_raw(0, -0.866025403784439, 0.5, -1, 1) -- front right, top
MotorsMatrix:add_motor_raw(1, -0.866025403784439, 0.5, 1, 2)  -- front right, bottom
MotorsMatrix:add_motor_raw(2, 0, -1, -1, 3)                   -- rear, top
MotorsMatrix:add_motor_raw(3, 0, -1, 1, 4)                    -- rear, bottom
MotorsMatrix:add_motor_raw(4, 0.866025403784439, 0.5, -1, 5)  -- front left, top
MotorsMatrix:add_motor_raw(5, 0.866025403784439, 0.5, 1, 6)   -- front left, bottom
assert(MotorsMatrix:init(6), "Failed to init MotorsMatrix")
motors:set_frame_string("Y6B")

vl_add_layers(base geometry geo dataset calibration features matching sfm model mapping tracking pose filter
              pipeline tools)

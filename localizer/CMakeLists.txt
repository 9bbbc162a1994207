# The localizer: everything a device needs to build and use a localization
# model. Layers, lowest first.
vl_add_layers(base geometry geo dataset calibration features matching sfm model mapping tracking pose filter
              pipeline tools)

vl_add_layers(base geometry geo dataset features matching sfm model mapping tracking pose filter
              pipeline tools)

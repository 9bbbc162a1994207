vl_add_layers(base geometry geo dataset features matching sfm model tracking pose filter
              pipeline tools)

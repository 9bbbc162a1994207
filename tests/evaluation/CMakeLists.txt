vl_add_layers(importers metrics scoring results bench report tools)

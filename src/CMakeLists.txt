# placeholder: engine sources are added here as they land

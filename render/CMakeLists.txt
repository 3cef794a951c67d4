# Owned by the render plugin (issue 5). Placeholder until it lands.

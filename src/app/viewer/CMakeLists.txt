# The desktop viewer (issue 8): a separate executable, so the CLI never links GLFW/ImGui.

// Placeholder translation unit for header-only modules.

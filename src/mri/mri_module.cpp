// placeholder so the library is never empty; remove when the module has sources

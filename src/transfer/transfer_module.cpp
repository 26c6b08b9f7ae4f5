// placeholder so the library is never empty; the transfer module adds its sources here

# Pins of the PL I/O block (bsp/zynq/pl/pl_io.v) on a Digilent Zybo Z7-10 (xc7z010clg400-1),
# for bsp/zynq/pl/vivado/build.tcl. Package pins from Digilent's Zybo Z7 master XDC (Rev. B);
# every Pmod pin is 3.3 V LVCMOS (L298N inputs take >= 2.3 V as high; the ADC128S022 runs
# from 3.3 V). The wiring table is docs/pl_io.md's ("On a Zybo Z7-10").
#
# Pmod JC: the first L298N (channels 0 and 1) and channel 2's enable and IN1.
set_property -dict {PACKAGE_PIN V15 IOSTANDARD LVCMOS33} [get_ports {drive_en[0]}]  ;# JC1
set_property -dict {PACKAGE_PIN W15 IOSTANDARD LVCMOS33} [get_ports {drive_in1[0]}] ;# JC2
set_property -dict {PACKAGE_PIN T11 IOSTANDARD LVCMOS33} [get_ports {drive_in2[0]}] ;# JC3
set_property -dict {PACKAGE_PIN T10 IOSTANDARD LVCMOS33} [get_ports {drive_en[1]}]  ;# JC4
set_property -dict {PACKAGE_PIN W14 IOSTANDARD LVCMOS33} [get_ports {drive_in1[1]}] ;# JC7
set_property -dict {PACKAGE_PIN Y14 IOSTANDARD LVCMOS33} [get_ports {drive_in2[1]}] ;# JC8
set_property -dict {PACKAGE_PIN T12 IOSTANDARD LVCMOS33} [get_ports {drive_en[2]}]  ;# JC9
set_property -dict {PACKAGE_PIN U12 IOSTANDARD LVCMOS33} [get_ports {drive_in1[2]}] ;# JC10
# Pmod JD: the rest of channel 2, channels 3 and 4, channel 5's enable.
set_property -dict {PACKAGE_PIN T14 IOSTANDARD LVCMOS33} [get_ports {drive_in2[2]}] ;# JD1
set_property -dict {PACKAGE_PIN T15 IOSTANDARD LVCMOS33} [get_ports {drive_en[3]}]  ;# JD2
set_property -dict {PACKAGE_PIN P14 IOSTANDARD LVCMOS33} [get_ports {drive_in1[3]}] ;# JD3
set_property -dict {PACKAGE_PIN R14 IOSTANDARD LVCMOS33} [get_ports {drive_in2[3]}] ;# JD4
set_property -dict {PACKAGE_PIN U14 IOSTANDARD LVCMOS33} [get_ports {drive_en[4]}]  ;# JD7
set_property -dict {PACKAGE_PIN U15 IOSTANDARD LVCMOS33} [get_ports {drive_in1[4]}] ;# JD8
set_property -dict {PACKAGE_PIN V17 IOSTANDARD LVCMOS33} [get_ports {drive_in2[4]}] ;# JD9
set_property -dict {PACKAGE_PIN V18 IOSTANDARD LVCMOS33} [get_ports {drive_en[5]}]  ;# JD10
# Pmod JE: the ADC128S022 on the top row in Digilent's SPI order (CS, MOSI, MISO, SCK),
# channel 5's direction lines on the bottom row.
set_property -dict {PACKAGE_PIN V12 IOSTANDARD LVCMOS33} [get_ports {adc_cs_n}]     ;# JE1
set_property -dict {PACKAGE_PIN W16 IOSTANDARD LVCMOS33} [get_ports {adc_din}]      ;# JE2
set_property -dict {PACKAGE_PIN J15 IOSTANDARD LVCMOS33} [get_ports {adc_dout}]     ;# JE3
set_property -dict {PACKAGE_PIN H15 IOSTANDARD LVCMOS33} [get_ports {adc_sclk}]     ;# JE4
set_property -dict {PACKAGE_PIN V13 IOSTANDARD LVCMOS33} [get_ports {drive_in1[5]}] ;# JE7
set_property -dict {PACKAGE_PIN U17 IOSTANDARD LVCMOS33} [get_ports {drive_in2[5]}] ;# JE8

# Outputs at 12 mA, slow edges: a few cm of wire to the L298N and the ADC, nothing fast.
set_property -dict {DRIVE 12 SLEW SLOW} [get_ports {drive_en[*] drive_in1[*] drive_in2[*] adc_cs_n adc_din adc_sclk}]
# DOUT is sampled two clocks after SCLK's rising edge (pl_io_adc.v), not on an edge of the
# clock it comes with: the path from the pin is not timed against FCLK0.
set_false_path -from [get_ports adc_dout]
set_false_path -to [get_ports {drive_en[*] drive_in1[*] drive_in2[*] adc_cs_n adc_din adc_sclk}]
